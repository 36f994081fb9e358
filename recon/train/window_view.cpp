#include "recon/train/window_view.h"

#include <algorithm>
#include <cmath>

namespace lfg::train {

WindowView random_window_view(int source_width, int source_height, int width, int height, const Intrinsics& camera,
                              std::mt19937_64& rng) {
  WindowView v;
  v.view = fit_network_view(source_width, source_height, width, height, AspectMode::Crop);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double scale = kMinCropScale + (1 - kMinCropScale) * unit(rng);
  cv::Rect& r = v.view.region;
  const int w = std::max(1, static_cast<int>(r.width * scale)), h = std::max(1, static_cast<int>(r.height * scale));
  const double cx = camera.valid() ? camera.cx : (source_width - 1) * 0.5;
  const double cy = camera.valid() ? camera.cy : (source_height - 1) * 0.5;
  // The network's centre, (width - 1) / 2, is source pixel x + w / 2 - 0.5 (network_view.h).
  const int x = static_cast<int>(std::lround(cx + 0.5 - w * 0.5)), y = static_cast<int>(std::lround(cy + 0.5 - h * 0.5));
  r = cv::Rect(std::clamp(x, 0, source_width - w), std::clamp(y, 0, source_height - h), w, h);
  v.flip = unit(rng) < 0.5;
  return v;
}

WindowView centre_window_view(int source_width, int source_height, int width, int height) {
  return {fit_network_view(source_width, source_height, width, height, AspectMode::Crop), false};
}

cv::Mat view_image(const WindowView& v, const cv::Mat& rgb) {
  cv::Mat out = v.view.apply(rgb);
  if (v.flip) cv::flip(out, out, 1);
  return out;
}

cv::Mat view_labels(const WindowView& v, const cv::Mat& labels) {
  cv::Mat out = v.view.apply_labels(labels);
  if (v.flip) cv::flip(out, out, 1);
  return out;
}

}  // namespace lfg::train
