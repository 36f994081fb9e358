#include "recon/clip.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

double Clip::sample_interval() const {
  if (time.size() >= 2) return (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  return fps > 0 ? 1.0 / fps : 0.0;
}

std::vector<int> sample_indices(int count, double fps, double hz) {
  std::vector<int> out;
  if (count <= 0) return out;
  if (hz <= 0 || fps <= 0 || hz >= fps) {
    for (int i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  for (int k = 0;; ++k) {
    const int index = static_cast<int>(std::lround(k * fps / hz));
    if (index >= count) break;
    if (out.empty() || out.back() != index) out.push_back(index);
  }
  return out;
}

namespace {

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

void add_frame(Clip& clip, const cv::Mat& bgr, int index, const std::string& where) {
  if (bgr.empty()) throw file_error(where, "frame " + std::to_string(index) + " cannot be decoded");
  cv::Mat rgb;
  if (bgr.channels() == 1) cv::cvtColor(bgr, rgb, cv::COLOR_GRAY2RGB);
  else if (bgr.channels() == 4) cv::cvtColor(bgr, rgb, cv::COLOR_BGRA2RGB);
  else cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  if (rgb.depth() != CV_8U) rgb.convertTo(rgb, CV_8U, rgb.depth() == CV_16U ? 1.0 / 257 : 1.0);
  if (!clip.frames.empty() && rgb.size() != clip.frames[0].size())
    throw file_error(where, "frame " + std::to_string(index) + " is " + std::to_string(rgb.cols) + "x" +
                                std::to_string(rgb.rows) + ", the first frame is " + std::to_string(clip.width()) + "x" +
                                std::to_string(clip.height()));
  clip.frames.push_back(rgb);
  clip.frame_index.push_back(index);
  clip.time.push_back(clip.fps > 0 ? index / clip.fps : 0.0);
}

}  // namespace

Clip load_clip(const fs::path& path, const ClipOptions& options) {
  Clip clip;
  clip.source = path.string();
  if (!fs::exists(path)) throw file_error(clip.source, "no such file or folder");
  auto keep = [&](const std::vector<int>& wanted) {
    return options.max_frames > 0 && static_cast<int>(wanted.size()) > options.max_frames
               ? std::vector<int>(wanted.begin(), wanted.begin() + options.max_frames)
               : wanted;
  };
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path))
      if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw file_error(clip.source, "folder holds no .png or .jpg frames");
    clip.fps = options.folder_fps;
    clip.source_frames = static_cast<int>(files.size());
    for (int i : keep(sample_indices(clip.source_frames, clip.fps, options.hz)))
      add_frame(clip, cv::imread(files[i].string(), cv::IMREAD_UNCHANGED), i, files[i].string());
    return clip;
  }
  cv::VideoCapture video(clip.source, cv::CAP_FFMPEG);
  if (!video.isOpened()) throw file_error(clip.source, "cannot open as a video (not a video file, or an unsupported codec)");
  clip.fps = video.get(cv::CAP_PROP_FPS);
  if (!(clip.fps > 0) || clip.fps > 1000) clip.fps = 25;
  // The frame count in the container can be wrong; decode sequentially and pick the sampled ones.
  const int reported = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
  const auto wanted = keep(sample_indices(std::max(reported, 1) * 2 + 1000, clip.fps, options.hz));
  size_t next = 0;
  cv::Mat frame;
  int index = 0;
  for (; next < wanted.size() && video.read(frame); ++index)
    if (index == wanted[next]) {
      add_frame(clip, frame, index, clip.source);
      ++next;
    }
  clip.source_frames = std::max(index, reported);
  if (clip.frames.empty()) throw file_error(clip.source, "video holds no decodable frames");
  return clip;
}

}  // namespace lfg
