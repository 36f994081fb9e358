#include "recon/video_writer.h"

#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

namespace {

fs::path temp_beside(const fs::path& target, const std::string& tag) {
  return target.parent_path() / ("." + target.stem().string() + ".tmp-" + std::to_string(::getpid()) + tag + ".mp4");
}

bool open_opencv(cv::VideoWriter& writer, const fs::path& path, int width, int height, double fps) {
  return writer.open(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                     cv::Size(width, height));
}

FILE* open_ffmpeg(const fs::path& path, int width, int height, double fps) {
  const std::string command = "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(width) + "x" + std::to_string(height) + " -r " + std::to_string(fps) +
                              " -i - -c:v libx264 -pix_fmt yuv420p -crf 18 '" + path.string() + "'";
  return ::popen(command.c_str(), "w");
}

// Whether OpenCV's writer makes a file that decodes back (two frames of the real size).
bool opencv_works(const fs::path& target, int width, int height, double fps) {
  const fs::path probe = temp_beside(target, "-probe");
  cv::VideoWriter writer;
  bool ok = open_opencv(writer, probe, width, height, fps);
  if (ok) {
    const cv::Mat black(height, width, CV_8UC3, cv::Scalar::all(0));
    writer.write(black);
    writer.write(black);
    writer.release();
    ok = count_video_frames(probe) == 2;
  }
  std::error_code ec;
  fs::remove(probe, ec);
  return ok;
}

}  // namespace

int count_video_frames(const fs::path& path) {
  cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
  if (!capture.isOpened()) return -1;
  int frames = 0;
  while (capture.grab()) ++frames;
  return frames;
}

H264Writer::H264Writer(const fs::path& path, int width, int height, double fps)
    : path_(path), temp_(temp_beside(path, "")), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw file_error(path.string(), "H.264 (yuv420p) needs an even frame size, not " + std::to_string(width) + "x" +
                                        std::to_string(height));
  use_opencv_ = opencv_works(path, width, height, fps) && open_opencv(opencv_, temp_, width, height, fps);
  if (!use_opencv_) pipe_ = open_ffmpeg(temp_, width, height, fps);
  if (!use_opencv_ && !pipe_)
    throw file_error(path.string(), "cannot encode H.264 video (neither OpenCV's FFmpeg writer nor the ffmpeg program worked)");
}

H264Writer::~H264Writer() {
  if (opencv_.isOpened()) opencv_.release();
  if (pipe_) ::pclose(pipe_);
  std::error_code ec;
  if (!committed_) fs::remove(temp_, ec);
}

const char* H264Writer::encoder_name() const { return use_opencv_ ? "OpenCV" : "the ffmpeg program"; }

void H264Writer::write(const cv::Mat& frame) {
  if (frame.cols != width_ || frame.rows != height_ || (frame.type() != CV_8UC3 && frame.type() != CV_8UC4))
    throw file_error(path_.string(), "a video frame of another size or type than the video's");
  cv::Mat rgb;
  if (frame.type() == CV_8UC4) cv::cvtColor(frame, rgb, cv::COLOR_RGBA2RGB);
  else rgb = frame.isContinuous() ? frame : frame.clone();
  if (use_opencv_) {
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    opencv_.write(bgr);
  } else if (std::fwrite(rgb.data, 1, rgb.total() * 3, pipe_) != rgb.total() * 3) {
    throw file_error(path_.string(), "the ffmpeg program stopped taking frames");
  }
  ++frames_;
}

void H264Writer::finish() {
  if (use_opencv_) opencv_.release();
  const bool closed = use_opencv_ || ::pclose(pipe_) == 0;
  pipe_ = nullptr;
  const int decoded = closed ? count_video_frames(temp_) : -1;
  if (decoded != frames_)
    throw file_error(path_.string(), "the H.264 encoder (" + std::string(encoder_name()) + ") wrote " +
                                         (decoded < 0 ? std::string("no playable file") : std::to_string(decoded) + " frames") +
                                         " for " + std::to_string(frames_));
  finished_ = true;
}

void H264Writer::commit() {
  if (!finished_) finish();
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw file_error(path_.string(), "cannot move the finished video into place: " + ec.message());
  committed_ = true;
}

}  // namespace lfg
