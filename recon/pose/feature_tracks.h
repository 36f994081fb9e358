#pragma once
// Sparse point tracks across the observed frames of one window: Shi-Tomasi corners in the first frame
// followed frame to frame with pyramidal Lucas-Kanade (OpenCV), each step checked forward-backward so
// a track that slips off its point ends instead of drifting. The geometric pose refinement
// (window_pose_solver.h) lifts these tracks to 3D with the model's depth.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace lfg::pose {

struct TrackOptions {
  int max_corners = 500;
  double corner_quality = 0.005;   // of the strongest corner's response
  double min_distance = 4;         // pixels between corners (spread over the image)
  int window = 15;                 // LK window, pixels
  int pyramid_levels = 3;
  double max_forward_backward = 0.5;  // pixels: a step whose backward track misses by more ends the track
};

// One track: its pixel in each frame (pixel centres 0..W-1); `seen[f]` says whether frame f has it.
// Every track is seen in frame 0 and in a run of consecutive frames after it.
struct Track {
  std::vector<Eigen::Vector2d> pixel;
  std::vector<bool> seen;
  int length() const;  // frames that see it
};

// Tracks from frame 0 of `gray` (8-bit single-channel frames of one size) through the later frames;
// tracks seen in frame 0 alone are dropped. `mask` (8-bit, non-zero = usable; empty = everywhere)
// limits where corners are taken.
std::vector<Track> track_features(const std::vector<cv::Mat>& gray, const cv::Mat& mask = {},
                                  const TrackOptions& options = {});

}  // namespace lfg::pose
