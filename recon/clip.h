#pragma once
// A clip: frames of one front camera decoded from a video file or read from a folder of images,
// sampled at a requested rate. Audio streams and other tracks are ignored.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/prediction.h"

namespace lfg {

struct ClipOptions {
  double hz = 0;             // sampling rate; 0 keeps every frame
  double folder_fps = 10;    // frame rate assumed for a folder of images
  int max_frames = 0;        // 0 = no limit (after sampling)
};

struct Clip {
  std::string source;
  double fps = 0;                   // source frame rate
  int source_frames = 0;            // frames in the source before sampling
  std::vector<cv::Mat> frames;      // 8-bit RGB (CV_8UC3), all the same size
  std::vector<int> frame_index;     // source frame index of each sampled frame
  std::vector<double> time;         // seconds of each sampled frame
  Intrinsics intrinsics;            // when known (synthetic clips); invalid otherwise

  int width() const { return frames.empty() ? 0 : frames[0].cols; }
  int height() const { return frames.empty() ? 0 : frames[0].rows; }
  size_t size() const { return frames.size(); }
  double sample_interval() const;   // seconds between sampled frames
};

// Source frame indices kept when sampling `count` frames at `fps` down to `hz` (nearest frame to
// each tick k/hz; every frame when hz is 0 or not below fps).
std::vector<int> sample_indices(int count, double fps, double hz);

// Reads a video file (anything FFmpeg decodes) or a folder of .png/.jpg frames (sorted by name).
// Throws lfg::Error naming the path when it cannot be read or holds no frames.
Clip load_clip(const std::filesystem::path& path, const ClipOptions& options = {});

}  // namespace lfg
