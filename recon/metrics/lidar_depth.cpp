#include "recon/metrics/lidar_depth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "recon/error.h"
#include "recon/network_view.h"

namespace lfg::metrics {
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> depth_pngs(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw file_error(dir.string(), "is not a folder of LiDAR depth PNGs");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw file_error(dir.string(), "holds no LiDAR depth PNG");
  return out;
}

// Metres per pixel of a KITTI depth PNG (0 = no return).
cv::Mat read_lidar(const fs::path& png) {
  const cv::Mat raw = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw file_error(png.string(), "cannot be read as a PNG");
  if (raw.type() != CV_16UC1) throw file_error(png.string(), "is not a 16-bit single-channel depth PNG (KITTI's format)");
  cv::Mat metres;
  raw.convertTo(metres, CV_32F, 1.0 / 256.0);
  return metres;
}

double median(std::vector<float> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The (prediction, LiDAR) depth pairs of one frame: each LiDAR return inside the network view,
// sampled at the nearest network pixel.
struct Pairs {
  std::vector<float> pred, lidar;
};

Pairs frame_pairs(const PredictedFrame& f, int width, int height, const NetworkView& view, const cv::Mat& lidar,
                  const LidarDepthOptions& o) {
  Pairs p;
  for (int y = 0; y < lidar.rows; ++y)
    for (int x = 0; x < lidar.cols; ++x) {
      const float d = lidar.at<float>(y, x);
      if (!(d >= o.min_depth && d <= o.max_depth)) continue;
      const Eigen::Vector2d n = view.to_network(Eigen::Vector2d(x, y));
      const long u = std::lround(n.x()), v = std::lround(n.y());
      if (u < 0 || v < 0 || u >= width || v >= height) continue;
      const float z = f.local_points[3 * (static_cast<size_t>(v) * width + u) + 2];
      if (!(std::isfinite(z) && z > 0)) continue;
      p.pred.push_back(z);
      p.lidar.push_back(d);
    }
  return p;
}

}  // namespace

LidarDepthReport evaluate_lidar_depth(const Prediction& prediction, const fs::path& dir, const LidarDepthOptions& o) {
  const std::vector<fs::path> pngs = depth_pngs(dir);
  // Each source frame once, from the earliest window that observed it (as fusion takes it).
  std::map<int, const PredictedFrame*> frames;
  for (const auto& f : prediction.frames)
    if (!f.is_future && !f.local_points.empty()) {
      auto it = frames.find(f.frame_index);
      if (it == frames.end() || f.window < it->second->window) frames[f.frame_index] = &f;
    }
  if (frames.empty()) throw Error("the prediction has no observed frame with depth to score");
  if (frames.rbegin()->first >= static_cast<int>(pngs.size()))
    throw file_error(dir.string(), "holds " + std::to_string(pngs.size()) + " depth PNGs; the prediction has source frame " +
                                       std::to_string(frames.rbegin()->first));
  std::vector<Pairs> pairs;
  for (const auto& [index, f] : frames) {
    const cv::Mat lidar = read_lidar(pngs[static_cast<size_t>(index)]);
    const NetworkView view = prediction_network_view(prediction, lidar.cols, lidar.rows);
    pairs.push_back(frame_pairs(*f, prediction.width, prediction.height, view, lidar, o));
  }
  std::vector<float> all_pred, all_lidar;
  for (const Pairs& p : pairs) {
    all_pred.insert(all_pred.end(), p.pred.begin(), p.pred.end());
    all_lidar.insert(all_lidar.end(), p.lidar.begin(), p.lidar.end());
  }
  if (all_pred.empty()) throw file_error(dir.string(), "no LiDAR return falls on a predicted depth");
  LidarDepthReport r;
  r.frames = static_cast<int>(frames.size());
  r.clip_scale = median(all_lidar) / median(all_pred);
  DepthAccumulator clip, per_frame;
  const DepthFit clip_fit{r.clip_scale, 0, true};
  for (const Pairs& p : pairs) {
    if (p.pred.empty()) continue;
    const DepthFit own{median(p.lidar) / median(p.pred), 0, true};
    for (size_t i = 0; i < p.pred.size(); ++i) {
      clip.add(p.pred[i], p.lidar[i], clip_fit);
      per_frame.add(p.pred[i], p.lidar[i], own);
    }
  }
  r.clip = clip.scores();
  r.per_frame = per_frame.scores();
  return r;
}

nlohmann::json lidar_report_json(const LidarDepthReport& r) {
  auto scores = [](const DepthScores& s) {
    return nlohmann::json{{"abs_rel", s.abs_rel}, {"rmse", s.rmse}, {"delta1", s.delta1}, {"pixels", s.pixels}};
  };
  return {{"frames", r.frames}, {"clip_scale", r.clip_scale}, {"one_scale_for_the_clip", scores(r.clip)},
          {"one_scale_per_frame", scores(r.per_frame)}};
}

std::string lidar_report_table(const LidarDepthReport& r, const std::string& prediction, const std::string& dir) {
  char text[1024];
  std::snprintf(text, sizeof text,
                "%s against the LiDAR of %s: %d observed frames, %lld returns\n"
                "  %-28s %8s %8s %8s\n"
                "  %-28s %8.3f %8.2f %8.3f\n"
                "  %-28s %8.3f %8.2f %8.3f\n",
                prediction.c_str(), dir.c_str(), r.frames, static_cast<long long>(r.clip.pixels), "median scale",
                "AbsRel", "RMSE m", "d<1.25", ("one for the clip (" + std::to_string(r.clip_scale) + ")").c_str(),
                r.clip.abs_rel, r.clip.rmse, r.clip.delta1, "one per frame", r.per_frame.abs_rel, r.per_frame.rmse,
                r.per_frame.delta1);
  return text;
}

}  // namespace lfg::metrics
