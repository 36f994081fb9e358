#include "recon/fusion/metric_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lfg::fusion {
namespace {

void scale_points(PointCloud& cloud, float s) {
  for (Eigen::Vector3f& p : cloud.position) p *= s;
}

void scale_translation(Eigen::Matrix4f& pose, float s) { pose.topRightCorner<3, 1>() *= s; }

}  // namespace

double camera_road_height(const Prediction& p, const std::vector<const PredictedFrame*>& observed, const ChainResult& chain,
                          FilteredFrames& filtered, const GroundOptions& o, int samples) {
  std::vector<double> heights;
  const size_t n = observed.size(), count = std::min<size_t>(n, static_cast<size_t>(std::max(1, samples)));
  for (size_t k = 0; k < count; ++k) {
    const PredictedFrame& f = *observed[count > 1 ? k * (n - 1) / (count - 1) : 0];
    const GroundFit g = fit_ground(f, p.width, p.height, filtered.keep(f), o);
    if (g.ok) heights.push_back(g.height * chain.window_to_world[f.window].scale);
  }
  if (heights.empty()) return std::numeric_limits<double>::quiet_NaN();
  auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  return *mid;
}

void scale_scene(Scene4D& scene, double scale) {
  const float s = static_cast<float>(scale);
  scale_points(scene.static_cloud, s);
  scale_points(scene.predicted_cloud, s);
  for (DynamicFrame& d : scene.dynamic_frames) scale_points(d.points, s);
  for (DynamicInstance& i : scene.instances) {
    scale_points(i.points, s);  // object frame: the object's size
    for (Eigen::Matrix4f& pose : i.object_to_world) scale_translation(pose, s);
    for (PredictedPose& pose : i.predicted) scale_translation(pose.object_to_world, s);
  }
  for (SceneCamera& c : scene.cameras) scale_translation(c.cam_to_world, s);
  for (WindowAlignment& w : scene.windows) {
    w.window_to_world *= s;  // s * (s_w R | t): the rotation part carries the window's scale
    w.window_to_world(3, 3) = 1;
    w.scale *= scale;
    w.residual *= scale;
  }
  scene.voxel_size *= s;
}

}  // namespace lfg::fusion
