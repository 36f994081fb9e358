#pragma once
// A small hand-made Scene4D for the viewer's tests: two overlapping windows of 3 observed + 2 predicted
// frames at 10 Hz, a static cloud, one dynamic frame per camera and one moving instance.
#include <opencv2/core.hpp>

#include "recon/prediction.h"
#include "recon/scene.h"
#include "recon/semantics.h"

namespace lfg::test {

// Cameras (time: kind, window, frame):
//   0.0 obs w0 f0 | 0.1 obs w0 f1 | 0.2 obs w0 f2 | 0.3 obs w1 f3, fut w0 f3 (from f2)
//   0.4 obs w1 f4, fut w0 f4 (from f2) | 0.5 obs w1 f5 | 0.6 fut w1 f6 (from f5) | 0.7 fut w1 f7 (from f5)
// The instance has poses at 0.1, 0.2, 0.3 and moves +1 along x per frame. Cameras look along +z from
// x = 2 * frame index. The static cloud: a 5x5 grid of points on z = 5, classes cycling 0..6, confidence
// rising from 0 to 0.96.
inline Scene4D make_two_window_scene() {
  Scene4D scene;
  struct Cam {
    double time;
    bool future;
    int window, frame, from;
  };
  const Cam cams[] = {{0.0, false, 0, 0, -1}, {0.1, false, 0, 1, -1}, {0.2, false, 0, 2, -1},
                      {0.3, false, 1, 3, -1}, {0.3, true, 0, 3, 2},   {0.4, false, 1, 4, -1},
                      {0.4, true, 0, 4, 2},   {0.5, false, 1, 5, -1}, {0.6, true, 1, 6, 5},
                      {0.7, true, 1, 7, 5}};
  for (const auto& c : cams) {
    SceneCamera cam;
    cam.time = c.time;
    cam.is_future = c.future;
    cam.window = c.window;
    cam.frame_index = c.frame;
    cam.predicted_from = c.from;
    cam.cam_to_world(0, 3) = 2.0f * c.frame;
    cam.intrinsics = {100, 100, 80, 48};
    cam.width = 160;
    cam.height = 96;
    scene.cameras.push_back(cam);

    DynamicFrame frame;
    frame.time = c.time;
    frame.is_future = c.future;
    frame.frame_index = c.frame;
    frame.predicted_from = c.from;
    frame.points.push_back({float(c.frame), 0, 4}, {255, 0, 0}, 1, 0.9f);
    frame.instance.push_back(0);
    scene.dynamic_frames.push_back(frame);
  }
  for (int i = 0; i < 25; ++i)
    scene.static_cloud.push_back({float(i % 5) - 2, float(i / 5) - 2, 5}, {200, 200, 200}, uint8_t(i % 7),
                                 i * 0.04f);
  DynamicInstance car;
  car.id = 7;
  car.points.push_back({0, 0, 0}, {0, 0, 255}, 1, 1);
  for (int k = 1; k <= 3; ++k) {
    car.times.push_back(0.1 * k);
    car.frame_index.push_back(k);
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    pose(0, 3) = float(k);
    car.object_to_world.push_back(pose);
    car.is_future.push_back(false);
  }
  scene.instances.push_back(car);
  scene.has_semantics = scene.has_motion = true;
  return scene;
}

// Per-pixel maps of W x H with a left and a right half, for checking the frame panel's overlays.
struct HalvesMaps {
  int left_class = 2, right_class = 5;
  float left_motion = 0, right_motion = 1;
  float left_confidence = 0.1f, right_confidence = 0.9f;
  float left_depth = 2, right_depth = 20;  // with an invalid (zero) depth in the top-left pixel
};

// A prediction frame behind CAM (same index, kind and window) with HalvesMaps maps.
inline PredictedFrame halves_frame(const SceneCamera& cam, int width, int height, const HalvesMaps& m = {}) {
  PredictedFrame f;
  f.frame_index = cam.frame_index;
  f.is_future = cam.is_future;
  f.window = cam.window;
  f.time = cam.time;
  f.predicted_from = cam.predicted_from;
  const size_t n = static_cast<size_t>(width) * height;
  f.local_points.assign(n * 3, 0);
  f.world_points.assign(n * 3, 0);
  f.confidence.resize(n);
  f.motion.resize(n);
  f.semantics.assign(n * kNumClasses, 0);
  for (size_t i = 0; i < n; ++i) {
    const bool left = static_cast<int>(i % width) < width / 2;
    f.semantics[i * kNumClasses + (left ? m.left_class : m.right_class)] = 1;
    f.motion[i] = left ? m.left_motion : m.right_motion;
    f.confidence[i] = left ? m.left_confidence : m.right_confidence;
    f.local_points[i * 3 + 2] = i == 0 ? 0 : left ? m.left_depth : m.right_depth;
  }
  return f;
}

// The two-window scene with a uniform RGB image of IMAGE_RGB per camera and a 16x8 prediction of
// HalvesMaps for every camera.
inline std::pair<Scene4D, Prediction> two_window_scene_with_maps(const cv::Vec3b& image_rgb = {60, 120, 180}) {
  Scene4D scene = make_two_window_scene();
  Prediction p;
  p.width = 16;
  p.height = 8;
  p.observed = 3;
  p.future = 2;
  for (auto& cam : scene.cameras) {
    cam.image = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(image_rgb[0], image_rgb[1], image_rgb[2]));
    p.frames.push_back(halves_frame(cam, p.width, p.height));
  }
  return {std::move(scene), std::move(p)};
}

}  // namespace lfg::test
