#pragma once
// H.264 MP4 files written a frame at a time, for `lfg4d synth` (recon/synth/synth_output.h) and
// `lfg4d render --video`: through OpenCV's FFmpeg writer where it works, else the ffmpeg program
// (Debian's OpenCV has the writer, a custom build may lack it). Which one works is found by encoding
// two frames and decoding them back, so a writer that opens but writes nothing playable is skipped
// before any real frame is spent on it. The file is written under a temporary name beside the
// target and renamed only when it decodes to every frame written.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace lfg {

class H264Writer {
 public:
  // Frames of WIDTH x HEIGHT (even: yuv420p) at FPS. Throws lfg::Error naming PATH when no encoder works.
  H264Writer(const std::filesystem::path& path, int width, int height, double fps);
  ~H264Writer();  // removes the temporary file unless committed
  H264Writer(const H264Writer&) = delete;
  H264Writer& operator=(const H264Writer&) = delete;

  // An RGB8 frame of the writer's size (an RGBA8 one has its alpha dropped). Throws naming the path.
  void write(const cv::Mat& rgb);
  // Closes the encoder and checks that the file decodes to every frame written; throws naming the path.
  void finish();
  // Renames the finished file over the target.
  void commit();
  int frames_written() const { return frames_; }
  // "OpenCV" or "the ffmpeg program".
  const char* encoder_name() const;

 private:
  std::filesystem::path path_, temp_;
  int width_, height_, frames_ = 0;
  bool use_opencv_ = true, finished_ = false, committed_ = false;
  cv::VideoWriter opencv_;
  FILE* pipe_ = nullptr;
};

// The frames of a video file, counted by decoding it; -1 when it does not open.
int count_video_frames(const std::filesystem::path& path);

}  // namespace lfg
