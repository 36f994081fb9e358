#pragma once
// A hand-made street in metres with known answers, for the measuring tool's tests (tests/ui and
// tests/ui_gl): a road rising 5 % ahead, cameras riding level 1.5 m above it, a 2 m sign post beside
// it, and a car that speeds up from 36 to 72 km/h.
#include <cmath>

#include "recon/scene.h"

namespace lfg::test {

inline constexpr float kGrade = 0.05f;        // the road rises 5 cm per metre ahead (+z)
inline constexpr float kCameraHeight = 1.5f;  // above the road, straight up
inline constexpr float kRoofHeight = 1.4f;    // the car's one point, straight above its origin on the road
// Along the slope the road is longer than its run by this factor, and heights straight up are longer
// than heights across the road by it.
inline const double kSlope = std::sqrt(1.0 + kGrade * kGrade);

// World y of the road at depth Z (OpenCV axes: y down, so a rising road has a falling y).
inline float road_y(float z) { return kCameraHeight - kGrade * z; }

// Metres (metres_per_unit 1). Road points (class 0) every SPACING metres over x in [-8, 8], z in
// [0, 40], with a few points of a car mislabelled road 1 m above it near z = 20 (the fit must shrug
// them off); cameras every 5 m along x = 0, z = 0..40 (0.1 s apart), their axes the world's; a 2 m sign
// post (class 4) at x = 4, z = 20; object 0 drives along +z at x = -1.75 at 10 m/s for 0.5 s, then at 20
// m/s, observed every 0.1 s, its roof point a moving point of each frame.
inline Scene4D metric_street(float spacing = 0.5f) {
  Scene4D scene;
  scene.metres_per_unit = 1;
  scene.scale_from = "camera height 1.5 m (given)";
  const int nx = static_cast<int>(std::lround(16 / spacing)), nz = static_cast<int>(std::lround(40 / spacing));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= nz; ++j) {
      const float x = -8 + spacing * i, z = spacing * j;
      scene.static_cloud.push_back({x, road_y(z), z}, {90, 90, 90}, 0, 0.9f);
    }
  for (int k = 0; k < 6; ++k) scene.static_cloud.push_back({0.3f * k, road_y(20) - 1, 20}, {200, 0, 0}, 0, 0.9f);
  for (int k = 0; k <= 20; ++k) scene.static_cloud.push_back({4, road_y(20) - 0.1f * k, 20}, {220, 220, 220}, 4, 0.9f);
  for (int k = 0; k <= 8; ++k) {
    SceneCamera cam;
    cam.frame_index = k;
    cam.time = 0.1 * k;
    cam.cam_to_world(1, 3) = road_y(5.0f * k) - kCameraHeight;
    cam.cam_to_world(2, 3) = 5.0f * k;
    cam.intrinsics = {100, 100, 80, 48};
    cam.width = 160;
    cam.height = 96;
    scene.cameras.push_back(cam);
  }
  DynamicInstance car;
  car.points.push_back({0, -kRoofHeight, 0}, {0, 0, 255}, 1, 1);
  float z = 2;
  for (int k = 0; k <= 10; ++k) {
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    pose(0, 3) = -1.75f;
    pose(1, 3) = road_y(z);
    pose(2, 3) = z;
    car.times.push_back(0.1 * k);
    car.frame_index.push_back(k);
    car.object_to_world.push_back(pose);
    car.is_future.push_back(false);
    DynamicFrame frame;
    frame.frame_index = k;
    frame.time = 0.1 * k;
    frame.points.push_back({-1.75f, road_y(z) - kRoofHeight, z}, {0, 0, 255}, 1, 1);
    frame.instance.push_back(0);
    scene.dynamic_frames.push_back(frame);
    z += k < 5 ? 1.0f : 2.0f;  // 10 m/s, then 20 m/s (along z; the road's slope adds 0.125 %)
  }
  scene.instances.push_back(car);
  scene.has_semantics = scene.has_motion = true;
  return scene;
}

}  // namespace lfg::test
