#pragma once
// A small fused scene with known answers for the splat tests: a coloured grid as the static cloud,
// observed and predicted cameras along a known path, one moving object.
#include <Eigen/Geometry>
#include <cmath>

#include "recon/scene.h"

namespace lfg::test {

// Camera-to-world pose: yaw about the world y axis (down in OpenCV), centre at (x, 0, z).
inline Eigen::Matrix4f camera_pose(float yaw, float x, float z) {
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  pose.topLeftCorner<3, 3>() = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()).toRotationMatrix();
  pose.topRightCorner<3, 1>() = Eigen::Vector3f(x, 0, z);
  return pose;
}

// A grid of nx*ny*nz points with spacing h starting at `origin`, colours and labels by index.
inline PointCloud grid_cloud(int nx, int ny, int nz, float h, const Eigen::Vector3f& origin = Eigen::Vector3f::Zero()) {
  PointCloud cloud;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        cloud.push_back(origin + h * Eigen::Vector3f(i, j, k),
                        {static_cast<uint8_t>(10 * i), static_cast<uint8_t>(20 * j), static_cast<uint8_t>(30 * k)},
                        static_cast<uint8_t>((i + j + k) % 7), 0.5f + 0.05f * static_cast<float>(k));
  return cloud;
}

inline Scene4D small_scene() {
  Scene4D scene;
  scene.voxel_size = 0.1f;
  scene.static_cloud = grid_cloud(6, 5, 4, 0.1f);
  scene.predicted_cloud = grid_cloud(2, 2, 2, 0.1f, Eigen::Vector3f(0, 0, 2));
  for (int f = 0; f < 4; ++f) {
    SceneCamera camera;
    camera.frame_index = f;
    camera.time = 0.1 * f;
    camera.cam_to_world = camera_pose(0.1f * static_cast<float>(f), 0.2f * static_cast<float>(f), -1);
    camera.intrinsics = {100, 110, 31.5f, 23.5f};
    camera.width = 64, camera.height = 48;
    camera.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(200, 100, static_cast<double>(50 * f)));
    scene.cameras.push_back(camera);
  }
  // Frame 3 seen again by a second window (overlap): the exports keep one pose per frame.
  SceneCamera repeat = scene.cameras[3];
  repeat.window = 1;
  repeat.cam_to_world = camera_pose(1, 5, 5);
  scene.cameras.push_back(repeat);
  // Two predictions of frame 5, from frames 2 and 3: the one from frame 3 is kept.
  for (int from : {2, 3}) {
    SceneCamera future = scene.cameras[0];
    future.frame_index = 5, future.time = 0.5, future.is_future = true, future.predicted_from = from;
    future.cam_to_world = camera_pose(0.05f * static_cast<float>(from), 1, static_cast<float>(from));
    future.image = cv::Mat();
    scene.cameras.push_back(future);
  }

  DynamicInstance car;
  car.id = 7;
  car.label = 1;
  car.points = grid_cloud(3, 2, 2, 0.1f);
  for (int f = 0; f < 4; ++f) {
    car.times.push_back(0.1 * f);
    car.frame_index.push_back(f);
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    pose.topRightCorner<3, 1>() = Eigen::Vector3f(1.0f + 0.5f * static_cast<float>(f), 0, 3);
    car.object_to_world.push_back(pose);
    car.is_future.push_back(false);
  }
  scene.instances.push_back(car);
  for (int f = 0; f < 4; ++f) {
    DynamicFrame frame;
    frame.frame_index = f;
    frame.time = 0.1 * f;
    frame.points = grid_cloud(3, 2, 2, 0.1f, Eigen::Vector3f(1.0f + 0.5f * static_cast<float>(f), 0, 3));
    frame.instance.assign(frame.points.size(), 0);
    scene.dynamic_frames.push_back(frame);
  }
  return scene;
}

}  // namespace lfg::test
