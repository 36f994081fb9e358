#pragma once
// A clip: frames of one front camera decoded from a video file or read from a folder of images,
// sampled at a requested rate. Audio streams and other tracks are ignored.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/prediction.h"

namespace lfg {

// The height of KITTI's cameras above the road (Geiger et al., "Vision meets robotics", 2013: 1.65 m).
constexpr double kKittiCameraHeight = 1.65;

// Frame rate assumed for a folder of images when none is given (load_clip logs that it assumed it).
constexpr double kDefaultFolderFps = 10;

// Smallest frame width and height load_clip accepts: a folder of 1x1 images is no video, and would
// be "reconstructed" into a scene of noise.
constexpr int kMinFrameSide = 16;

struct ClipOptions {
  double hz = 0;          // sampling rate; 0 keeps every frame
  double fps = 0;         // frame rate of a folder of images (0: kDefaultFolderFps, with a warning); for a
                          // video only used when its container states no rate
  int first_tick = 0;     // the first sampled frame kept (a long clip's later segment); ticks, times and
                          // source indices stay the clip's own
  int max_frames = 0;     // 0 = no limit (after sampling, from first_tick)
  Intrinsics intrinsics;  // the camera's, in source pixels; invalid: a calib.txt beside a folder of
                          // frames (recon/camera_calibration.h) if there is one, else unknown
};

// Sampling grid: tick k is at time k/hz and takes the source frame nearest to it (frame k when hz is
// 0 or not below fps: every frame is a tick).
int tick_frame(int tick, double fps, double hz);

struct Clip {
  std::string source;
  double fps = 0;                   // source frame rate
  double hz = 0;                    // sampling grid rate; 0 = every source frame is a tick
  int source_frames = 0;            // frames in the source before sampling
  std::vector<cv::Mat> frames;      // 8-bit RGB (CV_8UC3), all the same size
  std::vector<int> frame_index;     // source frame index of each sampled frame
  std::vector<int> tick;            // grid tick of each sampled frame: frame_index = tick_frame(tick)
  std::vector<double> time;         // seconds of each sampled frame: frame_index / fps
  Intrinsics intrinsics;            // when known (synthetic clips); invalid otherwise
  // The camera's height above the road in metres when the clip says it: a KITTI calib.txt beside its
  // frames means KITTI's rig (kKittiCameraHeight); 0 = unknown. Fusion scales scenes to metres by it.
  double camera_height = 0;

  int width() const { return frames.empty() ? 0 : frames[0].cols; }
  int height() const { return frames.empty() ? 0 : frames[0].rows; }
  size_t size() const { return frames.size(); }
  double sample_interval() const;   // seconds between sampled frames
  // The source frame on grid tick k (also past the end of the clip: what a future frame predicts).
  int frame_of_tick(int k) const { return tick_frame(k, fps, hz); }
  double time_of_frame(int index) const { return fps > 0 ? index / fps : 0.0; }
  // Appends a sampled frame on tick k (its source frame and time follow from the grid).
  void add(const cv::Mat& rgb, int k);
};

// Source frame indices kept when sampling `count` frames at `fps` down to `hz`: tick_frame of
// k = 0, 1, ... while inside the clip (every frame when hz is 0 or not below fps).
std::vector<int> sample_indices(int count, double fps, double hz);

// A file a folder of frames is read from: .png, .jpg, .jpeg or .bmp (any case).
bool is_frame_image(const std::filesystem::path& path);

// Reads a video file (anything FFmpeg decodes) or a folder of .png/.jpg frames (sorted by name, at
// options.fps). Sampled frames lie on the grid of options.hz (clip.hz = 0 when it keeps every frame).
// Throws lfg::Error naming the path when it cannot be read, holds no frames or frames below
// kMinFrameSide.
Clip load_clip(const std::filesystem::path& path, const ClipOptions& options = {});

}  // namespace lfg
