#include "recon/fusion/move_scene.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "recon/fusion/sky_map.h"

namespace lfg::fusion {
namespace {

void move_points(PointCloud& cloud, const Eigen::Matrix3f& r, const Eigen::Vector3f& t) {
  for (Eigen::Vector3f& p : cloud.position) p = r * p + t;
}

}  // namespace

cv::Mat turn_sky_map(const cv::Mat& sky, const Eigen::Matrix3d& rotation) {
  if (sky.empty()) return sky;
  const int width = sky.cols, height = sky.rows;
  cv::Mat map_x(height, width, CV_32FC1), map_y(height, width, CV_32FC1);
  const Eigen::Matrix3d old_from_new = rotation.transpose();
  for (int row = 0; row < height; ++row) {
    const double elevation = M_PI / 2 - (row + 0.5) / height * M_PI;
    for (int col = 0; col < width; ++col) {
      const double azimuth = (col + 0.5) / width * 2 * M_PI - M_PI;
      const Eigen::Vector3d d(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation),
                              std::cos(elevation) * std::cos(azimuth));
      const Eigen::Vector2d texel = sky_texel(old_from_new * d, width, height);
      // Columns wrap around the horizon (remap's BORDER_WRAP); rows stop at the poles.
      map_x.at<float>(row, col) = static_cast<float>(texel.x() - 0.5);
      map_y.at<float>(row, col) = static_cast<float>(std::clamp(texel.y() - 0.5, 0.0, height - 1.0));
    }
  }
  cv::Mat turned;
  cv::remap(sky, turned, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_WRAP);  // premultiplied: blends correctly
  return turned;
}

void move_scene(Scene4D& scene, const Eigen::Matrix4f& new_from_old) {
  const Eigen::Matrix3f r = new_from_old.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = new_from_old.topRightCorner<3, 1>();
  move_points(scene.static_cloud, r, t);
  move_points(scene.predicted_cloud, r, t);
  for (DynamicFrame& d : scene.dynamic_frames) move_points(d.points, r, t);
  for (DynamicInstance& i : scene.instances) {
    for (Eigen::Matrix4f& pose : i.object_to_world) pose = new_from_old * pose;
    for (PredictedPose& pose : i.predicted) pose.object_to_world = new_from_old * pose.object_to_world;
  }
  for (SceneCamera& c : scene.cameras) c.cam_to_world = new_from_old * c.cam_to_world;
  for (WindowAlignment& w : scene.windows) w.window_to_world = new_from_old * w.window_to_world;
  scene.sky = turn_sky_map(scene.sky, r.cast<double>());
}

}  // namespace lfg::fusion
