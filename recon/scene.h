#pragma once
// The fused 4D scene: what fusion produces from a prediction and what splats, the renderer and the
// viewer consume. World frame = the first observed camera's frame (its pose is the identity); OpenCV
// camera axes.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/prediction.h"

namespace lfg {

// Structure-of-arrays point set (positions in the world frame unless stated otherwise).
struct PointCloud {
  std::vector<Eigen::Vector3f> position;
  std::vector<std::array<uint8_t, 3>> color;  // RGB
  std::vector<uint8_t> label;                 // semantic class 0..6
  std::vector<float> confidence;              // mean confidence in [0,1]
  std::vector<uint16_t> observations;         // how many frame pixels fell into this point
  std::vector<uint16_t> frame_count;          // how many distinct frames saw this point

  size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  void clear();
  void reserve(size_t n);
  void push_back(const Eigen::Vector3f& p, const std::array<uint8_t, 3>& rgb, uint8_t cls, float conf,
                 uint16_t seen = 1, uint16_t frames = 1);
};

// One frame's camera on the trajectory, observed or predicted.
struct SceneCamera {
  int window = 0;
  int frame_index = 0;
  double time = 0;
  bool is_future = false;
  int predicted_from = -1;                  // future frames: the last observed frame of their window
  bool held_out = false;                    // observed, but kept out of the clouds (FuseOptions::hold_out_every)
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();  // after window chaining
  Intrinsics intrinsics;
  int width = 0, height = 0;
  cv::Mat image;                            // RGB frame (empty when unknown)
};

// The moving pixels of one time step, in the world frame.
struct DynamicFrame {
  int frame_index = 0;
  double time = 0;
  bool is_future = false;
  int predicted_from = -1;
  PointCloud points;
  std::vector<int32_t> instance;  // per point: index into Scene4D::instances, -1 when unassigned
};

// The pose a window's predicted (future) frame gives a tracked object, to compare with the pose later
// observed at the same frame.
struct PredictedPose {
  double time = 0;
  int frame_index = 0;
  int predicted_from = -1;  // the last observed frame of the window that predicted it
  Eigen::Matrix4f object_to_world = Eigen::Matrix4f::Identity();
};

// A moving object tracked over time: its points in its own (object) frame and its rigid pose per frame.
struct DynamicInstance {
  int id = 0;
  uint8_t label = 1;
  PointCloud points;                           // object frame
  std::vector<double> times;                   // increasing; observed frames (what splats interpolate)
  std::vector<int> frame_index;
  std::vector<Eigen::Matrix4f> object_to_world;  // one per time
  std::vector<bool> is_future;
  // Poses in predicted frames, sorted by (time, predicted_from); several windows may predict one time.
  std::vector<PredictedPose> predicted;
};

// How one window was placed in the world frame.
struct WindowAlignment {
  int window = 0;
  Eigen::Matrix4f window_to_world = Eigen::Matrix4f::Identity();  // similarity: s*R | t
  double scale = 1;
  double residual = 0;  // robust RMS of the fit on the overlap (world units)
  int correspondences = 0;
  int segment = 0;      // increases after a window that could not be chained (fusion's --allow-gaps)
};

struct Scene4D {
  PointCloud static_cloud;
  // Static points of the predicted (future) frames, fused apart from the observed ones so a user can
  // compare what LFG predicted with what it later saw.
  PointCloud predicted_cloud;
  std::vector<DynamicFrame> dynamic_frames;  // sorted by time; observed and predicted
  std::vector<DynamicInstance> instances;
  std::vector<SceneCamera> cameras;          // trajectory, sorted by (time, is_future)
  std::vector<WindowAlignment> windows;
  // The sky behind the scene, as seen by the observed frames that are not held out: an equirectangular
  // CV_8UC4 map of world directions (recon/fusion/sky_map.h has its convention); empty when none.
  cv::Mat sky;
  float voxel_size = 0;
  bool has_semantics = false, has_motion = false;
  // Units of every position (points, cameras, objects, voxel size): metres when metres_per_unit is 1
  // (the scene was scaled by the camera's height above the road, or is ground truth), the model's own
  // when it is 0 (unknown). scale_from says where the metres came from.
  double metres_per_unit = 0;
  std::string scale_from;
  bool metric() const { return metres_per_unit > 0; }
};

}  // namespace lfg
