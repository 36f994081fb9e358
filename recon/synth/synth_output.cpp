#include "recon/synth/synth_output.h"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "recon/atomic_file.h"
#include "recon/clip.h"
#include "recon/error.h"
#include "recon/prediction_io.h"

namespace lfg {
namespace fs = std::filesystem;

namespace {

// Removes a temporary file or folder unless released.
class TempPath {
 public:
  explicit TempPath(fs::path p) : path_(std::move(p)) {}
  ~TempPath() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  const fs::path& path() const { return path_; }
  void move_to(const fs::path& target) {
    std::error_code ec;
    if (fs::is_directory(target)) fs::remove_all(target, ec);
    fs::rename(path_, target, ec);
    if (ec) throw file_error(target.string(), "cannot move the finished output into place: " + ec.message());
    path_.clear();
  }

 private:
  fs::path path_;
};

fs::path temp_beside(const fs::path& target, const std::string& extension) {
  return target.parent_path() / ("." + target.stem().string() + ".tmp-" + std::to_string(::getpid()) + extension);
}

bool encode_with_opencv(const std::vector<cv::Mat>& frames, double fps, const fs::path& path) {
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                         frames[0].size());
  if (!writer.isOpened()) return false;
  cv::Mat bgr;
  for (const cv::Mat& f : frames) {
    cv::cvtColor(f, bgr, cv::COLOR_RGB2BGR);
    writer.write(bgr);
  }
  writer.release();
  return true;
}

bool encode_with_ffmpeg_program(const std::vector<cv::Mat>& frames, double fps, const fs::path& path) {
  const std::string command = "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(frames[0].cols) + "x" + std::to_string(frames[0].rows) + " -r " +
                              std::to_string(fps) + " -i - -c:v libx264 -pix_fmt yuv420p -crf 18 '" + path.string() + "'";
  FILE* pipe = ::popen(command.c_str(), "w");
  if (!pipe) return false;
  bool ok = true;
  for (const cv::Mat& f : frames) {
    const cv::Mat c = f.isContinuous() ? f : f.clone();
    ok &= std::fwrite(c.data, 1, c.total() * 3, pipe) == c.total() * 3;
  }
  return ::pclose(pipe) == 0 && ok;
}

}  // namespace

namespace {

// Encodes to a temporary file beside `path` and returns it (removed on destruction unless moved).
std::unique_ptr<TempPath> encode_h264_temp(const std::vector<cv::Mat>& frames, double fps, const fs::path& path) {
  if (frames.empty()) throw file_error(path.string(), "no frames to write");
  auto temp = std::make_unique<TempPath>(temp_beside(path, ".mp4"));
  const auto decodes = [&] {
    try {
      return load_clip(temp->path()).size() == frames.size();
    } catch (const Error&) {
      return false;
    }
  };
  if (!(encode_with_opencv(frames, fps, temp->path()) && decodes()) &&
      !(encode_with_ffmpeg_program(frames, fps, temp->path()) && decodes()))
    throw file_error(path.string(), "cannot encode H.264 video (neither OpenCV's FFmpeg writer nor the ffmpeg program worked)");
  return temp;
}

}  // namespace

SynthOutputPaths write_synthetic_clip(const SynthClip& clip, double hz, const fs::path& dir, bool png) {
  ensure_writable_dir(dir);
  SynthOutputPaths out{dir / "clip.mp4", dir / "gt.npz", {}};
  // Everything is produced under temporary names first and moved into place only once all succeeded.
  auto video = encode_h264_temp(clip.frames, hz, out.video);
  std::unique_ptr<TempPath> frames;
  if (png) {
    out.frames = dir / "frames";
    frames = std::make_unique<TempPath>(temp_beside(out.frames, ""));
    fs::create_directories(frames->path());
    cv::Mat bgr;
    for (size_t i = 0; i < clip.frames.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", i);
      cv::cvtColor(clip.frames[i], bgr, cv::COLOR_RGB2BGR);
      if (!cv::imwrite((frames->path() / name).string(), bgr)) throw file_error((out.frames / name).string(), "cannot write PNG");
    }
  }
  save_prediction(clip.gt, out.ground_truth);
  video->move_to(out.video);
  if (frames) frames->move_to(out.frames);
  return out;
}

}  // namespace lfg
