#include "recon/synth/synth_output.h"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/prediction_io.h"
#include "recon/video_writer.h"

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

}  // namespace

SynthOutputPaths write_synthetic_clip(const SynthClip& clip, double hz, const fs::path& dir, bool png) {
  ensure_writable_dir(dir);
  SynthOutputPaths out{dir / "clip.mp4", dir / "gt.npz", {}};
  // Everything is produced under temporary names first and moved into place only once all succeeded.
  if (clip.frames.empty()) throw file_error(out.video.string(), "no frames to write");
  H264Writer video(out.video, clip.frames[0].cols, clip.frames[0].rows, hz);
  for (const cv::Mat& frame : clip.frames) video.write(frame);
  video.finish();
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
  video.commit();
  if (frames) frames->move_to(out.frames);
  return out;
}

}  // namespace lfg
