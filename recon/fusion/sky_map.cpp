#include "recon/fusion/sky_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "recon/semantics.h"

namespace lfg::fusion {

Eigen::Vector2d sky_texel(const Eigen::Vector3d& d, int width, int height) {
  const double n = d.norm();
  const double azimuth = std::atan2(d.x(), d.z());
  const double elevation = std::asin(std::clamp(-d.y() / n, -1.0, 1.0));
  return {(azimuth + M_PI) / (2 * M_PI) * width, (M_PI / 2 - elevation) / M_PI * height};
}

SkyMapBuilder::SkyMapBuilder(const Intrinsics& k) {
  const double texels_per_radian = 0.5 * std::max(k.fx, k.fy);
  width_ = std::clamp(2 * static_cast<int>(std::ceil(M_PI * texels_per_radian)), 16, kMaxWidth);
  height_ = width_ / 2;
  sum_.assign(static_cast<size_t>(width_) * height_ * 3, 0.0f);
  count_.assign(static_cast<size_t>(width_) * height_, 0);
}

void SkyMapBuilder::add(const uint8_t* image, const uint8_t* labels, int w, int h, const Intrinsics& k,
                        const Eigen::Matrix4f& cam_to_world) {
  if (!image || !labels || w <= 0 || h <= 0 || !k.valid()) return;
  cv::Mat sky(h, w, CV_8UC1);
  for (int i = 0; i < w * h; ++i) sky.data[i] = labels[i] == static_cast<uint8_t>(SemanticClass::Sky) ? 255 : 0;
  cv::erode(sky, sky, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const Eigen::Matrix3d r = cam_to_world.topLeftCorner<3, 3>().cast<double>();
  bool any = false;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!sky.at<uint8_t>(v, u)) continue;
      const Eigen::Vector3d d = r * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector2d t = sky_texel(d, width_, height_);
      const int col = std::clamp(static_cast<int>(t.x()), 0, width_ - 1);
      const int row = std::clamp(static_cast<int>(t.y()), 0, height_ - 1);
      const size_t texel = static_cast<size_t>(row) * width_ + col;
      const uint8_t* rgb = image + 3 * (static_cast<size_t>(v) * w + u);
      for (int c = 0; c < 3; ++c) sum_[3 * texel + c] += rgb[c];
      ++count_[texel];
      any = true;
    }
  frames_ += any;
}

cv::Mat SkyMapBuilder::finish() const {
  if (frames_ == 0) return {};
  cv::Mat map(height_, width_, CV_8UC4, cv::Scalar::all(0));
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col) {
      const size_t texel = static_cast<size_t>(row) * width_ + col;
      if (!count_[texel]) continue;
      auto& out = map.at<cv::Vec4b>(row, col);
      for (int c = 0; c < 3; ++c) out[c] = cv::saturate_cast<uint8_t>(sum_[3 * texel + c] / count_[texel]);
      out[3] = 255;
    }
  // Each column's sky carried up to the zenith, and down through its gaps (a branch or a wire in front
  // of it), where no frame saw it: the nearest seen sky colour above, so a view that looks higher than
  // the frames did (the viewer's orbit) sees sky, not a hole. Not below the lowest seen sky: what lies
  // behind the scene there is hills and trees as often as sky (carried down to the horizon, the held-out
  // highway frames scored 0.4 dB worse).
  for (int col = 0; col < width_; ++col) {
    int top = -1, bottom = -1;
    for (int row = 0; row < height_ / 2; ++row)
      if (map.at<cv::Vec4b>(row, col)[3]) bottom = row, top = top < 0 ? row : top;
    if (top < 0) continue;
    for (int row = 0; row < top; ++row) map.at<cv::Vec4b>(row, col) = map.at<cv::Vec4b>(top, col);
    for (int row = top + 1; row < bottom; ++row)
      if (!map.at<cv::Vec4b>(row, col)[3]) map.at<cv::Vec4b>(row, col) = map.at<cv::Vec4b>(row - 1, col);
  }
  // The edge fades over kFeatherTexels (premultiplied): a texel spans several pixels of a large view,
  // and a hard edge drew the map's texel steps as a staircase against the background.
  cv::Mat seen, distance;
  cv::extractChannel(map, seen, 3);
  cv::distanceTransform(seen, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col) {
      const float d = distance.at<float>(row, col);
      if (d <= 0 || d >= kFeatherTexels) continue;
      auto& texel = map.at<cv::Vec4b>(row, col);
      const float a = d / kFeatherTexels;
      for (int c = 0; c < 4; ++c) texel[c] = cv::saturate_cast<uint8_t>(texel[c] * a);
    }
  return map;
}

}  // namespace lfg::fusion
