#include "recon/fusion/object_regions.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "recon/semantics.h"

namespace lfg::fusion {

int object_regions(const cv::Mat& candidates, const float* depth, size_t stride, cv::Mat& labels, float depth_jump) {
  const int w = candidates.cols, h = candidates.rows;
  auto depth_at = [&](int x, int y) { return depth[(static_cast<size_t>(y) * w + x) * stride]; };
  cv::Mat cut = candidates.clone();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = depth_at(x, y);
      auto jumps = [&](int xn, int yn) {
        if (xn >= w || yn >= h) return false;
        const float dn = depth_at(xn, yn);
        return std::abs(dn - d) > depth_jump * std::min(dn, d);
      };
      if (jumps(x + 1, y) || jumps(x, y + 1)) cut.at<uint8_t>(y, x) = 0;
    }
  const int count = cv::connectedComponents(cut, labels, 4, CV_32S);
  // The cut pixels themselves join the neighbouring region nearest in depth (else every object
  // would lose its outline).
  const cv::Mat cut_labels = labels.clone();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!candidates.at<uint8_t>(y, x) || cut_labels.at<int>(y, x)) continue;
      const float d = depth_at(x, y);
      float best = std::numeric_limits<float>::max();
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int xn = x + dx, yn = y + dy;
        if (xn < 0 || yn < 0 || xn >= w || yn >= h || !cut_labels.at<int>(yn, xn)) continue;
        const float gap = std::abs(depth_at(xn, yn) - d);
        if (gap < best) {
          best = gap;
          labels.at<int>(y, x) = cut_labels.at<int>(yn, xn);
        }
      }
    }
  return count;
}

std::vector<std::vector<uint32_t>> movable_regions(const uint8_t* classes, const float* depth, int width, int height,
                                                   float depth_jump, int min_pixels) {
  const size_t n = static_cast<size_t>(width) * height;
  cv::Mat candidates = cv::Mat::zeros(height, width, CV_8U);
  for (size_t i = 0; i < n; ++i)
    if (can_move(static_cast<SemanticClass>(classes[i])) && std::isfinite(depth[i]) && depth[i] > 0) candidates.data[i] = 255;
  cv::Mat labels;
  const int count = object_regions(candidates, depth, 1, labels, depth_jump);
  std::vector<std::vector<uint32_t>> all(count);
  for (size_t i = 0; i < n; ++i)
    if (const int l = labels.at<int>(static_cast<int>(i)); l > 0 && candidates.data[i]) all[l].push_back(static_cast<uint32_t>(i));
  std::vector<std::vector<uint32_t>> kept;
  for (auto& px : all)
    if (static_cast<int>(px.size()) >= min_pixels) kept.push_back(std::move(px));
  return kept;
}

}  // namespace lfg::fusion
