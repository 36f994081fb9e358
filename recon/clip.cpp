#include "recon/clip.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include "recon/camera_calibration.h"
#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

double Clip::sample_interval() const {
  if (time.size() >= 2) return (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  return fps > 0 ? 1.0 / fps : 0.0;
}

int tick_frame(int tick, double fps, double hz) {
  if (hz <= 0 || fps <= 0 || hz >= fps) return tick;
  // An extreme rate (--fps 1e308, --hz 1e-300) puts tick 1 past any int: it is past every clip,
  // which ends the sampling instead of overflowing into an endless list of frame 0.
  const double frame = std::round(tick * fps / hz);
  return frame < static_cast<double>(std::numeric_limits<int>::max()) ? static_cast<int>(frame)
                                                                       : std::numeric_limits<int>::max();
}

void Clip::add(const cv::Mat& rgb, int k) {
  frames.push_back(rgb);
  tick.push_back(k);
  frame_index.push_back(frame_of_tick(k));
  time.push_back(time_of_frame(frame_index.back()));
}

std::vector<int> sample_indices(int count, double fps, double hz) {
  // fps/hz > 1, so consecutive ticks never round to the same frame: at most `count` ticks.
  std::vector<int> out;
  for (int k = 0; tick_frame(k, fps, hz) < count; ++k) out.push_back(tick_frame(k, fps, hz));
  return out;
}

namespace {

// Appends source frame `index`, the clip's tick `k`, converted to 8-bit RGB.
void add_frame(Clip& clip, const cv::Mat& bgr, int k, const std::string& where) {
  const int index = clip.frame_of_tick(k);
  if (bgr.empty()) throw file_error(where, "frame " + std::to_string(index) + " cannot be decoded");
  cv::Mat rgb;
  if (bgr.channels() == 1) cv::cvtColor(bgr, rgb, cv::COLOR_GRAY2RGB);
  else if (bgr.channels() == 4) cv::cvtColor(bgr, rgb, cv::COLOR_BGRA2RGB);
  else cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  if (rgb.depth() != CV_8U) rgb.convertTo(rgb, CV_8U, rgb.depth() == CV_16U ? 1.0 / 257 : 1.0);
  if (rgb.cols < kMinFrameSide || rgb.rows < kMinFrameSide)
    throw file_error(where, "frame " + std::to_string(index) + " is " + std::to_string(rgb.cols) + "x" +
                                std::to_string(rgb.rows) + " pixels; a clip's frames must be at least " +
                                std::to_string(kMinFrameSide) + "x" + std::to_string(kMinFrameSide));
  if (!clip.frames.empty() && rgb.size() != clip.frames[0].size())
    throw file_error(where, "frame " + std::to_string(index) + " is " + std::to_string(rgb.cols) + "x" +
                                std::to_string(rgb.rows) + ", the first frame is " + std::to_string(clip.width()) + "x" +
                                std::to_string(clip.height()));
  clip.add(rgb, k);
}

std::string past_the_end(int first_tick) {
  return "holds no sampled frame " + std::to_string(first_tick) + " (the clip ends before it)";
}

// The grid rate actually used: 0 (every frame) when sampling would not drop frames.
double grid_hz(double hz, double fps) { return hz > 0 && fps > 0 && hz < fps ? hz : 0.0; }

}  // namespace

bool is_frame_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

Clip load_clip(const fs::path& path, const ClipOptions& options) {
  Clip clip;
  clip.source = path.string();
  if (!fs::exists(path)) throw file_error(clip.source, "no such file or folder");
  if (options.first_tick < 0) throw file_error(clip.source, "a negative first frame");
  // The end of the ticks first_tick, first_tick + 1, ... whose source frame is below `count`, at most
  // max_frames of them.
  auto ticks = [&](int count) {
    const int n = static_cast<int>(sample_indices(count, clip.fps, clip.hz).size());
    return options.max_frames > 0 ? std::min(n, options.first_tick + options.max_frames) : n;
  };
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path))
      if (e.is_regular_file() && is_frame_image(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw file_error(clip.source, "folder holds no .png or .jpg frames");
    clip.fps = options.fps;
    if (!(clip.fps > 0)) {
      clip.fps = kDefaultFolderFps;
      spdlog::warn("{}: a folder of frames states no frame rate; assuming {} fps (set it with --fps)", clip.source,
                   kDefaultFolderFps);
    }
    clip.hz = grid_hz(options.hz, clip.fps);
    clip.source_frames = static_cast<int>(files.size());
    for (int k = options.first_tick, n = ticks(clip.source_frames); k < n; ++k) {
      const fs::path& file = files[clip.frame_of_tick(k)];
      add_frame(clip, cv::imread(file.string(), cv::IMREAD_UNCHANGED), k, file.string());
    }
    if (clip.frames.empty()) throw file_error(clip.source, past_the_end(options.first_tick));
    clip.intrinsics = options.intrinsics;
    if (const fs::path calib = find_calib_beside(path); !clip.intrinsics.valid() && !calib.empty()) {
      clip.intrinsics = read_projection_calib(calib);
      clip.camera_height = kKittiCameraHeight;
      spdlog::info("{}: camera intrinsics from {}: fx {} fy {} cx {} cy {}; KITTI's camera height, {} m", clip.source,
                   calib.string(), clip.intrinsics.fx, clip.intrinsics.fy, clip.intrinsics.cx, clip.intrinsics.cy,
                   kKittiCameraHeight);
    }
    return clip;
  }
  cv::VideoCapture video(clip.source, cv::CAP_FFMPEG);
  if (!video.isOpened()) throw file_error(clip.source, "cannot open as a video (not a video file, or an unsupported codec)");
  const double stated = video.get(cv::CAP_PROP_FPS);
  clip.fps = stated > 0 && stated <= 1000 ? stated : options.fps > 0 ? options.fps : 25;
  if (options.fps > 0 && std::abs(options.fps - clip.fps) > 1e-6 * clip.fps)
    spdlog::warn("{}: the video states {} fps; --fps {} is used for folders of frames and videos that state none",
                 clip.source, clip.fps, options.fps);
  clip.hz = grid_hz(options.hz, clip.fps);
  // The frame count in the container can be wrong; decode sequentially and pick the sampled ones.
  const int reported = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
  const int wanted = ticks(std::max(reported, 1) * 2 + 1000);
  int next = options.first_tick;
  const int first_index = clip.frame_of_tick(next);
  cv::Mat frame;
  int index = 0;
  for (; index < first_index && next < wanted && video.grab(); ++index) {
  }  // frames before the range are demuxed, not converted
  for (; next < wanted && video.read(frame); ++index)
    if (index == clip.frame_of_tick(next)) {
      add_frame(clip, frame, next, clip.source);
      ++next;
    }
  clip.source_frames = std::max(index, reported);
  if (clip.frames.empty())
    throw file_error(clip.source, options.first_tick > 0 ? past_the_end(options.first_tick) : "video holds no decodable frames");
  clip.intrinsics = options.intrinsics;
  return clip;
}

}  // namespace lfg
