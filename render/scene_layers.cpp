#include "render/scene_layers.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "recon/error.h"

namespace lfg::render {
namespace {

constexpr PointColoring kColorings[] = {PointColoring::Rgb,        PointColoring::Semantic, PointColoring::Depth,
                                        PointColoring::Confidence, PointColoring::Motion,   PointColoring::ObservedPredicted};

Rgba8 rgba(const Rgb8& c, uint8_t a = 255) { return {c[0], c[1], c[2], a}; }

bool shows_frame(const LayerOptions& options, bool is_future) {
  return options.frames == FrameFilter::All || (options.frames == FrameFilter::Predicted) == is_future;
}
Eigen::Vector3f centre(const SceneCamera& cam) { return cam.cam_to_world.topRightCorner<3, 1>(); }

// Whether a point at P is near enough the scene to draw (LayerOptions::max_distance).
struct NearScene {
  Eigen::Vector3f centre;
  float max_squared;  // infinite when the rule is off
  NearScene(const LayerOptions& options, const SceneScale& scale)
      : centre(scale.center),
        max_squared(options.max_distance > 0 ? std::pow(options.max_distance * scale.extent, 2.0f)
                                             : std::numeric_limits<float>::infinity()) {}
  bool operator()(const Eigen::Vector3f& p) const { return (p - centre).squaredNorm() <= max_squared; }
};

// Points of CLOUD that pass the filters, coloured by their distance from DEPTH_ORIGIN over twice the
// scene's extent in depth colouring.
void append_points(const PointCloud& cloud, const LayerOptions& options, const Eigen::Vector3f& depth_origin,
                   const SceneScale& scale, bool moving, bool future, PointLayer& out) {
  out.positions.reserve(out.positions.size() + cloud.size());
  out.colors.reserve(out.colors.size() + cloud.size());
  const float inv_range = 1.0f / std::max(2 * scale.extent, 1e-6f);
  const NearScene near(options, scale);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!options.shows(cloud.label[i], cloud.confidence[i]) || !near(cloud.position[i])) continue;
    const float d = options.color == PointColoring::Depth ? (cloud.position[i] - depth_origin).norm() * inv_range : 0;
    out.positions.push_back(cloud.position[i]);
    out.colors.push_back(point_color(options.color, cloud.color[i], cloud.label[i], cloud.confidence[i], d, moving, future));
  }
  out.point_size_px = options.point_size;
}

// Gaussians that pass the filters, scaled by the splat scale and recoloured unless the colouring is RGB.
void append_splats(const std::vector<splat::Gaussian>& gaussians, const LayerOptions& options,
                   const Eigen::Vector3f& depth_origin, const SceneScale& scale, bool moving,
                   std::vector<splat::Gaussian>& out) {
  out.reserve(out.size() + gaussians.size());
  const float inv_range = 1.0f / std::max(2 * scale.extent, 1e-6f);
  const NearScene near(options, scale);
  for (const auto& g : gaussians) {
    if (!options.shows(g.label, g.confidence) || !near(g.position)) continue;
    splat::Gaussian s = g;
    s.scale *= options.splat_scale;
    if (options.color != PointColoring::Rgb) {
      const float d = (g.position - depth_origin).norm() * inv_range;
      const Rgb8 c = point_color(options.color, {0, 0, 0}, g.label, g.confidence, d, moving, false);
      s.color = Eigen::Vector3f(c[0], c[1], c[2]) / 255.0f;
    }
    out.push_back(s);
  }
}

// Observed path in blue; each window's predicted future in red from the frame it was predicted from,
// the current prediction's bright and the others faint.
void add_trajectory(LineLayer& lines, const Scene4D& scene, const LayerOptions& options, int current_source) {
  if (shows_frame(options, false)) {
    std::vector<Eigen::Vector3f> observed;
    for (const auto& cam : scene.cameras)
      if (!cam.is_future) observed.push_back(centre(cam));
    lines.add_polyline(observed, kObservedColor);
  }
  if (!shows_frame(options, true)) return;
  Rgba8 faint = kPredictedColor;
  faint[3] = 70;
  std::vector<const SceneCamera*> predicted;
  for (const auto& cam : scene.cameras)
    if (cam.is_future) predicted.push_back(&cam);
  std::stable_sort(predicted.begin(), predicted.end(),
                   [](const SceneCamera* a, const SceneCamera* b) { return a->window < b->window; });
  std::vector<Eigen::Vector3f> future;
  int window = -1, source = -1;
  auto flush = [&] {
    if (future.size() > 1) lines.add_polyline(future, source == current_source ? kPredictedColor : faint);
    future.clear();
  };
  for (const SceneCamera* cam : predicted) {
    if (cam->window != window) {
      flush();
      window = cam->window;
      source = cam->predicted_from;
      for (const auto& src : scene.cameras)
        if (!src.is_future && src.frame_index == cam->predicted_from) {
          future.push_back(centre(src));
          break;
        }
    }
    future.push_back(centre(*cam));
  }
  flush();
}

// The drawn cameras' frustums; the one at t (and the selected one) larger and yellow, with the frame's
// image.
void add_cameras(TimeLayers& out, const Scene4D& scene, const LayerOptions& options, const VisibleAt& visible, double t,
                 int selected, const SceneScale& scale) {
  for (const int i : drawn_cameras(scene, options, t)) {
    const SceneCamera& cam = scene.cameras[i];
    const bool current = i == visible.camera || i == selected;
    Rgba8 color = current ? kCurrentColor : cam.is_future ? kPredictedColor : kObservedColor;
    if (!current) color[3] = 150;
    const FrustumShape shape{cam.cam_to_world, cam.intrinsics, cam.width, cam.height,
                             current ? 1.5f * scale.frustum_depth : scale.frustum_depth};
    add_frustum(out.lines, shape, color);
    const auto corners = shape.corners();
    if (i == visible.camera && !cam.image.empty())
      out.images.push_back({{corners[0], corners[1], corners[2], corners[3]}, cam.image, 0.9f});
  }
}

// Each instance visible at t: its box at its pose interpolated to t (as its splats are placed), and its
// trail up to its current pose, red where the poses come from predicted frames.
void add_instances(LineLayer& lines, const Scene4D& scene, const VisibleAt& visible, double t) {
  for (const auto& vis : visible.instances) {
    const DynamicInstance& inst = scene.instances[vis.instance];
    const Rgba8 color = rgba(class_color(inst.label));
    splat::DynamicObject track;  // for its pose interpolation
    track.times = inst.times;
    track.object_to_world = inst.object_to_world;
    Eigen::AlignedBox3f box;
    for (const auto& p : inst.points.position) box.extend(p);
    if (!box.isEmpty()) add_box(lines, track.pose_at(t), box.min(), box.max(), color);
    for (int k = 1; k <= vis.pose; ++k)
      lines.add_segment(inst.object_to_world[k - 1].topRightCorner<3, 1>(), inst.object_to_world[k].topRightCorner<3, 1>(),
                        inst.is_future.size() > static_cast<size_t>(k) && inst.is_future[k] ? kPredictedColor : color);
  }
}

}  // namespace

LayerOptions automatic_layers(bool through_frame, LayerOptions layers) {
  layers.cameras = layers.trajectory = layers.grid = layers.instances = !through_frame;
  layers.as_splats = through_frame;
  return layers;
}

const char* point_coloring_name(PointColoring c) {
  switch (c) {
    case PointColoring::Rgb: return "rgb";
    case PointColoring::Semantic: return "semantic";
    case PointColoring::Depth: return "depth";
    case PointColoring::Confidence: return "confidence";
    case PointColoring::Motion: return "motion";
    case PointColoring::ObservedPredicted: return "observed-predicted";
  }
  return "rgb";
}

PointColoring parse_point_coloring(const std::string& text) {
  for (PointColoring c : kColorings)
    if (text == point_coloring_name(c)) return c;
  throw Error("unknown point colouring '" + text + "' (rgb, semantic, depth, confidence, motion, observed-predicted)");
}

Rgb8 point_color(PointColoring coloring, const std::array<uint8_t, 3>& rgb, uint8_t label, float confidence,
                 float depth01, bool moving, bool future) {
  switch (coloring) {
    case PointColoring::Rgb: {
      if (!future) return rgb;
      Rgb8 tinted;
      for (int c = 0; c < 3; ++c)
        tinted[c] = static_cast<uint8_t>(std::lround((1 - kPredictedTint) * rgb[c] + kPredictedTint * kPredictedColor[c]));
      return tinted;
    }
    case PointColoring::Semantic: return class_color(label);
    case PointColoring::Depth: return turbo(depth01);
    case PointColoring::Confidence: return magma(confidence);
    case PointColoring::Motion: return moving ? kMovingColor : kStillColor;
    case PointColoring::ObservedPredicted: {
      const auto& c = future ? kPredictedColor : kObservedColor;
      return {c[0], c[1], c[2]};
    }
  }
  return rgb;
}

const char* frame_filter_name(FrameFilter f) {
  switch (f) {
    case FrameFilter::All: return "all";
    case FrameFilter::Observed: return "observed";
    case FrameFilter::Predicted: return "predicted";
  }
  return "all";
}

FrameFilter parse_frame_filter(const std::string& text) {
  for (FrameFilter f : {FrameFilter::All, FrameFilter::Observed, FrameFilter::Predicted})
    if (text == frame_filter_name(f)) return f;
  throw Error("unknown frame filter '" + text + "' (all, observed, predicted)");
}

std::vector<int> drawn_cameras(const Scene4D& scene, const LayerOptions& options, double t) {
  const double reach = kFrustumTrailFrames * frame_period(scene) + kTimeEpsilon;
  std::vector<int> out;
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    const SceneCamera& cam = scene.cameras[i];
    if (!cam.intrinsics.valid() || cam.width <= 0 || !shows_frame(options, cam.is_future)) continue;
    if (options.all_frustums || std::abs(cam.time - t) <= reach) out.push_back(static_cast<int>(i));
  }
  return out;
}

int current_prediction_source(const Scene4D& scene, const VisibleAt& visible, double t) {
  if (visible.camera >= 0 && scene.cameras[visible.camera].is_future) return scene.cameras[visible.camera].predicted_from;
  int source = -1;
  double source_time = -1e300;
  for (const auto& cam : scene.cameras)
    if (cam.is_future && cam.predicted_from >= 0)
      for (const auto& from : scene.cameras)
        if (!from.is_future && from.frame_index == cam.predicted_from && from.time <= t + kTimeEpsilon &&
            from.time > source_time) {
          source = cam.predicted_from;
          source_time = from.time;
        }
  return source;
}

Eigen::Vector3f depth_origin(const Scene4D& scene, const VisibleAt& visible, const SceneScale& scale) {
  return visible.camera >= 0 ? centre(scene.cameras[visible.camera]) : scale.center;
}

std::vector<DrawnPoints> drawn_point_sets(const Scene4D& scene, const LayerOptions& options, const VisibleAt& visible) {
  std::vector<DrawnPoints> out;
  // The static cloud is fused from observed frames, the predicted cloud from predicted ones.
  if (options.static_cloud && shows_frame(options, false)) out.push_back({PointSet::Static, &scene.static_cloud});
  if ((options.predicted_cloud || options.frames == FrameFilter::Predicted) && shows_frame(options, true))
    out.push_back({PointSet::Predicted, &scene.predicted_cloud});
  if (options.dynamic && visible.dynamic_frame >= 0) {
    const DynamicFrame& frame = scene.dynamic_frames[visible.dynamic_frame];
    if (shows_frame(options, frame.is_future)) out.push_back({PointSet::Moving, &frame.points, &frame});
  }
  return out;
}

bool draws_point(const LayerOptions& options, const SceneScale& scale, uint8_t label, float confidence,
                 const Eigen::Vector3f& p) {
  return options.shows(label, confidence) && NearScene(options, scale)(p);
}

StaticLayers build_static_layers(const Scene4D& scene, const splat::GaussianScene* gaussians,
                                 const LayerOptions& options, const Eigen::Vector3f& depth_origin,
                                 const SceneScale& scale) {
  StaticLayers out;
  // Splat mode draws the static splats; a scene without any keeps its static points.
  const bool static_splats = options.as_splats && gaussians && !gaussians->static_gaussians.empty();
  for (const DrawnPoints& d : drawn_point_sets(scene, options, VisibleAt{})) {
    if (d.set == PointSet::Static && static_splats)
      append_splats(gaussians->static_gaussians, options, depth_origin, scale, false, out.splats);
    else
      append_points(*d.cloud, options, depth_origin, scale, false, d.set == PointSet::Predicted, out.points);
  }
  out.points.point_size_px = options.point_size;
  if (options.sky) out.sky = scene.sky;
  return out;
}

TimeLayers build_time_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerOptions& options,
                             const VisibleAt& visible, double t, int selected, const SceneScale& scale) {
  TimeLayers out;
  out.points.point_size_px = options.point_size;
  out.lines.width_px = 1.5f;
  const Eigen::Vector3f ego = depth_origin(scene, visible, scale);

  const bool splat_objects = options.as_splats && gaussians && !gaussians->objects.empty();
  if (!splat_objects)
    for (const DrawnPoints& d : drawn_point_sets(scene, options, visible))
      if (d.set == PointSet::Moving) append_points(*d.cloud, options, ego, scale, true, d.frame->is_future, out.points);
  if (options.dynamic && splat_objects && shows_frame(options, false))  // splats follow the observed poses
    append_splats(gaussians->dynamic_at_time(t), options, ego, scale, true, out.splats);
  if (options.grid) {
    const int cells = 2 * static_cast<int>(std::ceil(1.2f * scale.extent / scale.grid_step));
    add_ground_grid(out.lines, scale.center, scale.ground_y, scale.grid_step, cells, {90, 90, 100, 160});
  }
  if (options.trajectory) add_trajectory(out.lines, scene, options, current_prediction_source(scene, visible, t));
  if (options.cameras) add_cameras(out, scene, options, visible, t, selected, scale);
  if (options.instances) add_instances(out.lines, scene, visible, t);
  return out;
}

SceneLayers scene_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerOptions& options,
                         const VisibleAt& visible, double t, const SceneScale& scale) {
  StaticLayers fixed = build_static_layers(scene, gaussians, options, depth_origin(scene, visible, scale), scale);
  TimeLayers moving = build_time_layers(scene, gaussians, options, visible, t, -1, scale);
  SceneLayers layers;
  layers.points.push_back(std::move(fixed.points));
  layers.points.push_back(std::move(moving.points));
  layers.splats = std::move(fixed.splats);
  layers.sky = fixed.sky;
  layers.splats.insert(layers.splats.end(), moving.splats.begin(), moving.splats.end());
  layers.lines = std::move(moving.lines);
  layers.images = std::move(moving.images);
  return layers;
}

float ground_height(const Scene4D& scene) {
  std::vector<float> ys;
  const PointCloud& cloud = scene.static_cloud;
  for (size_t i = 0; i < cloud.size() && i < cloud.label.size(); ++i)
    if (cloud.label[i] == 0) ys.push_back(cloud.position[i].y());
  if (ys.size() >= 50) {
    std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
    return ys[ys.size() / 2];
  }
  return (scene.cameras.empty() ? 0.0f : scene.cameras[0].cam_to_world(1, 3)) + 1.5f;
}

void add_frustum(LineLayer& lines, const FrustumShape& frustum, const Rgba8& color) {
  const auto k = frustum.corners();
  const Eigen::Vector3f apex = frustum.cam_to_world.topRightCorner<3, 1>();
  for (int i = 0; i < 4; ++i) {
    lines.add_segment(apex, k[i], color);
    lines.add_segment(k[i], k[(i + 1) % 4], color);
  }
}

void add_box(LineLayer& lines, const Eigen::Matrix4f& pose, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
             const Rgba8& color) {
  Eigen::Vector3f c[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f local(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
    c[i] = (pose * local.homogeneous()).head<3>();
  }
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) lines.add_segment(c[i], c[i | bit], color);
}

void add_ground_grid(LineLayer& lines, const Eigen::Vector3f& centre, float height, float spacing, int cells,
                     const Rgba8& color) {
  const float half = 0.5f * spacing * cells;
  const float x0 = std::round(centre.x() / spacing) * spacing, z0 = std::round(centre.z() / spacing) * spacing;
  for (int i = 0; i <= cells; ++i) {
    const float o = -half + i * spacing;
    lines.add_segment({x0 + o, height, z0 - half}, {x0 + o, height, z0 + half}, color);
    lines.add_segment({x0 - half, height, z0 + o}, {x0 + half, height, z0 + o}, color);
  }
}

}  // namespace lfg::render
