#include "render/scene_layers.h"

#include <algorithm>
#include <cmath>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/color_maps.h"
#include "splat/gaussian.h"

namespace lfg::render {
namespace {

using Rgb = std::array<uint8_t, 3>;

constexpr PointColoring kColorings[] = {PointColoring::Rgb,        PointColoring::Semantic, PointColoring::Depth,
                                        PointColoring::Confidence, PointColoring::Motion,   PointColoring::ObservedPredicted};

Rgb rgb(const Rgba8& c) { return {c[0], c[1], c[2]}; }

// Colours of one cloud; MOVING and FUTURE say what the whole cloud is (static clouds are neither).
std::vector<Rgb> cloud_colors(const PointCloud& cloud, PointColoring coloring, bool moving, bool future,
                              const Camera* depth_camera) {
  std::vector<Rgb> out(cloud.size());
  switch (coloring) {
    case PointColoring::Rgb:
      return cloud.color;
    case PointColoring::Semantic:
      for (size_t i = 0; i < cloud.size(); ++i) out[i] = class_color(i < cloud.label.size() ? cloud.label[i] : -1);
      return out;
    case PointColoring::Depth:
      if (!depth_camera) throw Error("depth colouring needs a camera");
      return colors_by_depth(cloud.position, *depth_camera);
    case PointColoring::Confidence:
      for (size_t i = 0; i < cloud.size(); ++i) out[i] = magma(i < cloud.confidence.size() ? cloud.confidence[i] : 0);
      return out;
    case PointColoring::Motion:
      std::fill(out.begin(), out.end(), magma(moving ? 0.9f : 0.15f));
      return out;
    case PointColoring::ObservedPredicted:
      std::fill(out.begin(), out.end(), rgb(future ? kPredictedColor : kObservedColor));
      return out;
  }
  return out;
}

FrustumShape frustum_of(const SceneCamera& cam, float depth) {
  FrustumShape f;
  f.cam_to_world = cam.cam_to_world;
  f.intrinsics = cam.intrinsics;
  f.width = cam.width;
  f.height = cam.height;
  f.depth = depth;
  return f;
}

Eigen::Vector3f centre(const SceneCamera& cam) { return cam.cam_to_world.topRightCorner<3, 1>(); }

void add_trajectory(LineLayer& lines, const Scene4D& scene) {
  std::vector<Eigen::Vector3f> observed;
  for (const auto& c : scene.cameras)
    if (!c.is_future) observed.push_back(centre(c));
  lines.add_polyline(observed, kObservedColor);
  // Each window's future branches off its last observed frame.
  std::vector<int> windows;
  for (const auto& c : scene.cameras)
    if (c.is_future && std::find(windows.begin(), windows.end(), c.window) == windows.end()) windows.push_back(c.window);
  for (int w : windows) {
    std::vector<Eigen::Vector3f> branch;
    for (const auto& c : scene.cameras) {
      if (!c.is_future || c.window != w) continue;
      if (branch.empty())
        for (const auto& o : scene.cameras)
          if (!o.is_future && o.frame_index == c.predicted_from) {
            branch.push_back(centre(o));
            break;
          }
      branch.push_back(centre(c));
    }
    lines.add_polyline(branch, kPredictedColor);
  }
}

void add_instances(LineLayer& lines, const Scene4D& scene, const SceneLayerOptions& options) {
  for (const auto& inst : scene.instances) {
    if (inst.times.empty()) continue;
    splat::DynamicObject track;  // for its pose interpolation
    track.times = inst.times;
    track.object_to_world = inst.object_to_world;
    const Rgb8 cls = class_color(inst.label);
    const Rgba8 color = {cls[0], cls[1], cls[2], 255};
    if (options.boxes && track.visible_at(options.time) && !inst.points.empty()) {
      Eigen::Vector3f lo = inst.points.position[0], hi = lo;
      for (const auto& p : inst.points.position) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      add_box(lines, track.pose_at(options.time), lo, hi, color);
    }
    if (options.trails)
      for (size_t k = 1; k < inst.times.size() && inst.times[k] <= options.time + 1e-6; ++k)
        lines.add_segment(inst.object_to_world[k - 1].topRightCorner<3, 1>(), inst.object_to_world[k].topRightCorner<3, 1>(),
                          inst.is_future.size() > k && inst.is_future[k] ? kPredictedColor : color);
  }
}

}  // namespace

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

std::vector<std::array<uint8_t, 3>> colors_by_depth(const std::vector<Eigen::Vector3f>& positions, const Camera& camera) {
  const Eigen::Vector4f row = camera.world_to_camera().row(2).transpose();
  std::vector<float> depth(positions.size());
  std::vector<float> visible;
  for (size_t i = 0; i < positions.size(); ++i) {
    depth[i] = row.head<3>().dot(positions[i]) + row.w();
    if (depth[i] > camera.near_plane) visible.push_back(depth[i]);
  }
  float lo = 0, hi = 1;
  if (!visible.empty()) {
    auto at = [&](double q) {
      auto it = visible.begin() + static_cast<ptrdiff_t>(q * (visible.size() - 1));
      std::nth_element(visible.begin(), it, visible.end());
      return *it;
    };
    lo = at(0.02);
    hi = at(0.98);
  }
  std::vector<std::array<uint8_t, 3>> out(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) out[i] = turbo(hi > lo ? (depth[i] - lo) / (hi - lo) : 0);
  return out;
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

SceneLayers scene_layers(const Scene4D& scene, const SceneLayerOptions& options, const Camera* depth_camera) {
  SceneLayers layers;
  if (options.static_points && !scene.static_cloud.empty()) {
    PointLayer p;
    p.positions = scene.static_cloud.position;
    p.colors = cloud_colors(scene.static_cloud, options.coloring, false, false, depth_camera);
    p.point_size_px = options.point_size_px;
    layers.points.push_back(std::move(p));
  }
  if (options.predicted_points && !scene.predicted_cloud.empty()) {
    PointLayer p;
    p.positions = scene.predicted_cloud.position;
    p.colors = cloud_colors(scene.predicted_cloud, options.coloring, false, true, depth_camera);
    p.point_size_px = options.point_size_px;
    layers.points.push_back(std::move(p));
  }
  // What is current at the time: the viewer's rule (recon/scene_at_time.h), observed frames first.
  const VisibleAt visible = visible_at(scene, options.time, FramePreference::Observed, 0);
  if (options.dynamic_points && visible.dynamic_frame >= 0)
    if (const DynamicFrame* f = &scene.dynamic_frames[visible.dynamic_frame]; !f->points.empty()) {
      PointLayer p;
      p.positions = f->points.position;
      p.colors = cloud_colors(f->points, options.coloring, true, f->is_future, depth_camera);
      p.point_size_px = options.point_size_px;
      layers.points.push_back(std::move(p));
    }
  const int current = visible.camera;
  if (options.grid) {
    const Eigen::Vector3f at = current >= 0 ? centre(scene.cameras[current]) : Eigen::Vector3f::Zero();
    add_ground_grid(layers.lines, at, ground_height(scene), options.grid_spacing, options.grid_cells, {120, 120, 130, 110});
  }
  if (options.trajectory) add_trajectory(layers.lines, scene);
  if (options.frustums)
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
      const SceneCamera& cam = scene.cameras[i];
      if (!cam.intrinsics.valid() || cam.width <= 0) continue;
      const bool is_current = static_cast<int>(i) == current;
      const FrustumShape shape = frustum_of(cam, options.frustum_depth * (is_current ? 1.5f : 1.0f));
      Rgba8 color = cam.is_future ? kPredictedColor : kObservedColor;
      if (!is_current) color[3] = 150;
      add_frustum(layers.lines, shape, color);
      if (is_current && options.frustum_images && !cam.image.empty()) {
        const auto k = shape.corners();
        layers.images.push_back({{k[0], k[1], k[2], k[3]}, cam.image});
      }
    }
  add_instances(layers.lines, scene, options);
  return layers;
}

}  // namespace lfg::render
