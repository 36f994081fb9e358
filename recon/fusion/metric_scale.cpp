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

double camera_road_height(const ChainResult& chain) {
  std::vector<double> heights;
  for (double h : chain.road_heights)
    if (std::isfinite(h) && h > 0) heights.push_back(h);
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
