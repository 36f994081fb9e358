#include "render/scene_scale.h"

#include <algorithm>
#include <cmath>

#include "render/scene_layers.h"

namespace lfg::render {
namespace {

// The q-quantile of VALUES (copied, partially sorted).
float quantile(std::vector<float> values, double q) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * (values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

// 1, 2 or 5 times a power of ten, the nearest at or above X.
float nice_step(float x) {
  const float p = std::pow(10.0f, std::floor(std::log10(std::max(x, 1e-6f))));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= x) return m * p;
  return 10 * p;
}

}  // namespace

SceneScale measure_scene(const Scene4D& scene) {
  SceneScale s;
  std::vector<Eigen::Vector3f> samples;
  const size_t n = scene.static_cloud.size();
  const size_t stride = std::max<size_t>(1, n / 20000);
  for (size_t i = 0; i < n; i += stride) samples.push_back(scene.static_cloud.position[i]);
  for (const auto& cam : scene.cameras) samples.push_back(cam.cam_to_world.topRightCorner<3, 1>());
  if (samples.empty()) return s;
  std::vector<float> xs, ys, zs;
  for (const auto& p : samples) {
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  }
  // The middle of the cloud's robust bounding box (5th..95th percentiles) grown to hold every camera,
  // so the whole drive is in view.
  Eigen::Vector3f lo(quantile(xs, 0.05), quantile(ys, 0.05), quantile(zs, 0.05));
  Eigen::Vector3f hi(quantile(xs, 0.95), quantile(ys, 0.95), quantile(zs, 0.95));
  for (const auto& cam : scene.cameras) {
    lo = lo.cwiseMin(cam.cam_to_world.topRightCorner<3, 1>());
    hi = hi.cwiseMax(cam.cam_to_world.topRightCorner<3, 1>());
  }
  s.lo = lo;
  s.hi = hi;
  s.center = 0.5f * (lo + hi);
  s.extent = std::max(0.5f * (hi - lo).norm(), 1e-3f);
  s.ground_y = ground_height(scene);
  // Frustums a fraction of the spacing between frames (or of the scene when there is one camera).
  std::vector<float> steps;
  for (size_t i = 1; i < scene.cameras.size(); ++i)
    steps.push_back((scene.cameras[i].cam_to_world.topRightCorner<3, 1>() -
                     scene.cameras[i - 1].cam_to_world.topRightCorner<3, 1>())
                        .norm());
  const float step = quantile(steps, 0.5);
  s.frustum_depth = step > 0 ? std::clamp(step * 0.6f, 0.01f * s.extent, 0.1f * s.extent) : 0.05f * s.extent;
  s.grid_step = nice_step(s.extent / 10);
  return s;
}

}  // namespace lfg::render
