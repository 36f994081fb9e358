#include "splat/init_from_scene.h"

#include <algorithm>
#include <limits>

#include "splat/nearest_neighbours.h"

namespace lfg::splat {

std::vector<Gaussian> gaussians_from_points(const PointCloud& points, float voxel_size, const InitOptions& options) {
  const size_t n = points.size();
  float min_scale = options.min_scale, max_scale = options.max_scale;
  if (min_scale <= 0) min_scale = voxel_size > 0 ? 0.1f * voxel_size : 3.2e-4f;  // 3DGS: dist² >= 1e-7
  if (max_scale <= 0) max_scale = voxel_size > 0 ? 3.0f * voxel_size : std::numeric_limits<float>::max();
  // A lone point has no neighbour to size it by; it gets the size of one voxel (or the lower clamp).
  const float lone_scale = voxel_size > 0 ? voxel_size : min_scale;

  const std::vector<float> distance = neighbour_rms_distances(points.position, options.neighbours, options.threads);
  std::vector<LocalShape> shapes;
  if (options.shape == SplatShape::PcaOriented)
    shapes = neighbour_shapes(points.position, options.shape_neighbours, options.threads);

  std::vector<Gaussian> out(n);
  for (size_t i = 0; i < n; ++i) {
    Gaussian& g = out[i];
    g.position = points.position[i];
    const float size = std::clamp((distance[i] > 0 ? distance[i] : lone_scale) * options.scale_factor, min_scale, max_scale);
    if (shapes.empty()) {
      g.scale.setConstant(size);
    } else {
      g.rotation = shapes[i].rotation;
      g.scale = (shapes[i].relative_sigma.cwiseMax(options.min_axis_ratio) * size).cwiseMin(max_scale);
    }
    if (!points.color.empty())
      g.color = Eigen::Vector3f(points.color[i][0], points.color[i][1], points.color[i][2]) / 255.0f;
    if (!points.label.empty()) g.label = points.label[i];
    g.confidence = points.confidence.empty() ? 1.0f : points.confidence[i];
    g.opacity = std::clamp(g.confidence, options.min_opacity, options.max_opacity);
  }
  return out;
}

GaussianScene init_from_scene(const Scene4D& scene, const InitOptions& options) {
  GaussianScene out;
  out.static_gaussians = gaussians_from_points(scene.static_cloud, scene.voxel_size, options);
  out.objects.reserve(scene.instances.size());
  for (const DynamicInstance& instance : scene.instances) {
    DynamicObject object;
    object.instance = instance.id;
    object.label = instance.label;
    object.gaussians = gaussians_from_points(instance.points, scene.voxel_size, options);
    if (instance.points.label.empty())
      for (Gaussian& g : object.gaussians) g.label = instance.label;
    object.times = instance.times;
    object.object_to_world = instance.object_to_world;
    object.is_future = instance.is_future;
    out.objects.push_back(std::move(object));
  }
  return out;
}

}  // namespace lfg::splat
