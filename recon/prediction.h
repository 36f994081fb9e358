#pragma once
// The data model that flows from the model (or the synthetic world) to fusion, splats and rendering:
// per-frame maps for windows of N observed and M future frames. Ground truth from `lfg4d synth` is
// the same type with every frame observed and the ground-truth extras (instance ids, images) filled.
//
// Conventions: OpenCV camera axes (x right, y down, z forward); poses are camera-to-world 4x4;
// maps are row-major H x W (x fastest), points interleaved xyz.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace lfg {

struct Intrinsics {
  float fx = 0, fy = 0, cx = 0, cy = 0;
  bool valid() const { return fx > 0 && fy > 0; }
  Eigen::Matrix3f matrix() const;
};

struct PredictedFrame {
  int window = 0;           // index of the window this frame came from
  int frame_index = 0;      // source video frame (for a future frame: the frame it predicts)
  double time = 0;          // seconds since the start of the clip
  bool is_future = false;   // predicted, not observed
  int predicted_from = -1;  // future frames: frame_index of the window's last observed frame; else -1
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();
  Intrinsics intrinsics;            // estimated from local points when the source does not know them
  std::vector<float> local_points;  // H*W*3, camera frame
  std::vector<float> world_points;  // H*W*3, world frame = cam_to_world * local
  std::vector<float> confidence;    // H*W, probability in [0,1]
  std::vector<float> semantics;     // H*W*7 class probabilities; empty when the model has no semantic head
  std::vector<float> motion;        // H*W probability of moving; empty when the model has no motion head
  std::vector<int32_t> instance;    // H*W ground-truth instance ids (0 = none); ground truth only
  std::vector<uint8_t> image;       // H*W*3 RGB of the frame, when known

  bool has_semantics() const { return !semantics.empty(); }
  bool has_motion() const { return !motion.empty(); }
  uint8_t label(size_t pixel) const;  // argmax class of a pixel (requires semantics)
  float depth(size_t pixel) const { return local_points[pixel * 3 + 2]; }
};

struct Prediction {
  enum class Kind { Prediction, GroundTruth };
  Kind kind = Kind::Prediction;
  int width = 0, height = 0;
  int observed = 0, future = 0;  // frames per window
  std::vector<PredictedFrame> frames;  // window-major; in each window observed frames, then future ones
  std::string model;    // model name or hash that produced it
  std::string options;  // JSON of the options used (hz, size, ...)

  size_t pixels() const { return static_cast<size_t>(width) * height; }
  int num_windows() const;
  std::vector<const PredictedFrame*> window_frames(int window) const;
};

// Recomputes world points from local points and poses (after a pose edit, say).
void update_world_points(PredictedFrame& frame);

// Least-squares pinhole fit u = fx X/Z + cx, v = fy Y/Z + cy over valid local points (pi3's rule,
// pixel centres 0..W-1). Returns invalid intrinsics when fewer than 3 points are usable.
Intrinsics fit_intrinsics(const std::vector<float>& local_points, int width, int height);

}  // namespace lfg
