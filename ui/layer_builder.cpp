#include "ui/layer_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/camera.h"
#include "render/scene_layers.h"

namespace lfg::ui {
namespace {

render::Rgba8 rgba(const render::Rgb8& c, uint8_t a = 255) { return {c[0], c[1], c[2], a}; }

}  // namespace

render::Rgb8 point_color(ColorMode mode, const std::array<uint8_t, 3>& rgb, uint8_t label, float confidence,
                         float depth01, bool moving, bool future) {
  switch (mode) {
    case ColorMode::Rgb: return rgb;
    case ColorMode::Semantic: return render::class_color(label);
    case ColorMode::Depth: return render::turbo(depth01);
    case ColorMode::Confidence: return render::magma(confidence);
    case ColorMode::Motion: return moving ? render::Rgb8{255, 120, 30} : render::Rgb8{70, 70, 80};
    case ColorMode::ObservedPredicted: {
      const auto& c = future ? kPredictedColor : kObservedColor;
      return {c[0], c[1], c[2]};
    }
  }
  return rgb;
}

void append_points(const PointCloud& cloud, const LayerSettings& layers, const Eigen::Vector3f& depth_origin,
                   float depth_range, bool moving, bool future, render::PointLayer& out) {
  out.positions.reserve(out.positions.size() + cloud.size());
  out.colors.reserve(out.colors.size() + cloud.size());
  const float inv_range = 1.0f / std::max(depth_range, 1e-6f);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!layers.shows(cloud.label[i], cloud.confidence[i])) continue;
    const float d = layers.color == ColorMode::Depth ? (cloud.position[i] - depth_origin).norm() * inv_range : 0;
    out.positions.push_back(cloud.position[i]);
    out.colors.push_back(point_color(layers.color, cloud.color[i], cloud.label[i], cloud.confidence[i], d, moving, future));
  }
  out.point_size_px = layers.point_size;
}

void append_splats(const std::vector<splat::Gaussian>& gaussians, const LayerSettings& layers,
                   const Eigen::Vector3f& depth_origin, float depth_range, bool moving, render::Rgb8* tint,
                   std::vector<splat::Gaussian>& out) {
  out.reserve(out.size() + gaussians.size());
  const float inv_range = 1.0f / std::max(depth_range, 1e-6f);
  for (const auto& g : gaussians) {
    if (!layers.shows(g.label, g.confidence)) continue;
    splat::Gaussian s = g;
    s.scale *= layers.splat_scale;
    if (layers.color != ColorMode::Rgb) {
      const float d = (g.position - depth_origin).norm() * inv_range;
      const std::array<uint8_t, 3> rgb = {0, 0, 0};
      const render::Rgb8 c = tint ? *tint : point_color(layers.color, rgb, g.label, g.confidence, d, moving, false);
      s.color = Eigen::Vector3f(c[0], c[1], c[2]) / 255.0f;
    }
    out.push_back(s);
  }
}

StaticLayers build_static_layers(const Scene4D& scene, const splat::GaussianScene* gaussians,
                                 const LayerSettings& layers, const Eigen::Vector3f& depth_origin,
                                 const render::SceneScale& scale) {
  StaticLayers out;
  const float range = 2 * scale.extent;
  // Splat mode draws the static splats; a scene without any keeps its static points.
  const bool static_splats = layers.as_splats && gaussians && !gaussians->static_gaussians.empty();
  if (layers.static_cloud && !static_splats)
    append_points(scene.static_cloud, layers, depth_origin, range, false, false, out.points);
  if (layers.predicted_cloud) append_points(scene.predicted_cloud, layers, depth_origin, range, false, true, out.points);
  out.points.point_size_px = layers.point_size;
  if (layers.static_cloud && static_splats)
    append_splats(gaussians->static_gaussians, layers, depth_origin, range, false, nullptr, out.splats);
  return out;
}

TimeLayers build_time_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerSettings& layers,
                             const VisibleAt& visible, double t, int selected, const render::SceneScale& scale) {
  TimeLayers out;
  out.points.point_size_px = layers.point_size;
  out.lines.width_px = 1.5f;
  const Eigen::Vector3f ego = visible.camera >= 0 ? Eigen::Vector3f(scene.cameras[visible.camera].cam_to_world.topRightCorner<3, 1>())
                                                  : scale.center;
  const float range = 2 * scale.extent;

  const bool splat_objects = layers.as_splats && gaussians && !gaussians->objects.empty();
  if (layers.dynamic && visible.dynamic_frame >= 0 && !splat_objects) {
    const DynamicFrame& frame = scene.dynamic_frames[visible.dynamic_frame];
    append_points(frame.points, layers, ego, range, true, frame.is_future, out.points);
  }
  if (layers.dynamic && splat_objects)
    append_splats(gaussians->dynamic_at_time(t), layers, ego, range, true, nullptr, out.splats);

  if (layers.grid) {
    const int cells = 2 * static_cast<int>(std::ceil(1.2f * scale.extent / scale.grid_step));
    render::add_ground_grid(out.lines, scale.center, scale.ground_y, scale.grid_step, cells, {90, 90, 100, 160});
  }

  if (layers.trajectory) {
    // Observed path in blue; each window's predicted future in red from the frame it was predicted from.
    std::vector<Eigen::Vector3f> observed;
    for (const auto& cam : scene.cameras)
      if (!cam.is_future) observed.push_back(cam.cam_to_world.topRightCorner<3, 1>());
    out.lines.add_polyline(observed, kObservedColor);
    std::vector<Eigen::Vector3f> future;
    int window = -1;
    auto flush = [&] {
      if (future.size() > 1) out.lines.add_polyline(future, kPredictedColor);
      future.clear();
    };
    std::vector<const SceneCamera*> predicted;
    for (const auto& cam : scene.cameras)
      if (cam.is_future) predicted.push_back(&cam);
    std::stable_sort(predicted.begin(), predicted.end(),
                     [](const SceneCamera* a, const SceneCamera* b) { return a->window < b->window; });
    for (const SceneCamera* cam : predicted) {
      if (cam->window != window) {
        flush();
        window = cam->window;
        for (const auto& src : scene.cameras)
          if (!src.is_future && src.frame_index == cam->predicted_from) {
            future.push_back(src.cam_to_world.topRightCorner<3, 1>());
            break;
          }
      }
      future.push_back(cam->cam_to_world.topRightCorner<3, 1>());
    }
    flush();
  }

  if (layers.cameras) {
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
      const SceneCamera& cam = scene.cameras[i];
      if (!cam.intrinsics.valid() || cam.width <= 0) continue;
      const bool current = static_cast<int>(i) == visible.camera || static_cast<int>(i) == selected;
      render::Rgba8 color = current ? kCurrentColor : cam.is_future ? kPredictedColor : kObservedColor;
      if (!current) color[3] = 150;
      render::FrustumShape shape{cam.cam_to_world, cam.intrinsics, cam.width, cam.height,
                                 current ? 1.5f * scale.frustum_depth : scale.frustum_depth};
      render::add_frustum(out.lines, shape, color);
      const auto corners = shape.corners();
      if (static_cast<int>(i) == visible.camera && !cam.image.empty())
        out.images.push_back({{corners[0], corners[1], corners[2], corners[3]}, cam.image, 0.9f});
    }
  }

  if (layers.instances) {
    for (const auto& vis : visible.instances) {
      const DynamicInstance& inst = scene.instances[vis.instance];
      const render::Rgba8 color = rgba(render::class_color(inst.label));
      Eigen::AlignedBox3f box;
      for (const auto& p : inst.points.position) box.extend(p);
      if (!box.isEmpty()) render::add_box(out.lines, inst.object_to_world[vis.pose], box.min(), box.max(), color);
      std::vector<Eigen::Vector3f> trail;
      for (int k = 0; k <= vis.pose; ++k) trail.push_back(inst.object_to_world[k].topRightCorner<3, 1>());
      out.lines.add_polyline(trail, color);
    }
  }
  return out;
}

}  // namespace lfg::ui
