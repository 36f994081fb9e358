#include "recon/fusion/dense_flow.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "recon/error.h"

namespace lfg::fusion {

FlowField dense_flow(const cv::Mat& gray0, const cv::Mat& gray1, float max_error) {
  if (gray0.type() != CV_8UC1 || gray1.type() != CV_8UC1 || gray0.size() != gray1.size())
    throw Error("dense flow: the frames must be 8-bit grey of one size");
  const cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  FlowField out;
  cv::Mat backward;
  dis->calc(gray0, gray1, out.flow);
  dis->calc(gray1, gray0, backward);
  const int w = gray0.cols, h = gray0.rows;
  out.valid = cv::Mat::zeros(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec2f f = out.flow.at<cv::Vec2f>(y, x);
      const float x1 = x + f[0], y1 = y + f[1];
      const int xi = static_cast<int>(std::lround(x1)), yi = static_cast<int>(std::lround(y1));
      if (xi < 0 || yi < 0 || xi >= w || yi >= h) continue;
      const cv::Vec2f b = backward.at<cv::Vec2f>(yi, xi);
      out.valid.at<uint8_t>(y, x) = std::hypot(x1 + b[0] - x, y1 + b[1] - y) <= max_error + 0.1f * std::hypot(f[0], f[1]);
    }
  return out;
}

FlowField guided_flow(const cv::Mat& gray0, const cv::Mat& gray1, const cv::Mat& guide, float max_error) {
  if (guide.type() != CV_32FC2 || guide.size() != gray0.size())
    throw Error("dense flow: the guide must be a two-channel float map of the frames' size");
  cv::Mat warped;
  cv::remap(gray1, warped, guide, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const FlowField rest = dense_flow(gray0, warped, max_error);
  const int w = gray0.cols, h = gray0.rows;
  cv::Mat at(h, w, CV_32FC2);  // where each pixel's remainder points in the warped frame
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec2f r = rest.flow.at<cv::Vec2f>(y, x);
      at.at<cv::Vec2f>(y, x) = {x + r[0], y + r[1]};
    }
  cv::Mat seen;
  cv::remap(guide, seen, at, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  FlowField out{cv::Mat(h, w, CV_32FC2), rest.valid.clone()};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec2f g = guide.at<cv::Vec2f>(y, x), s = seen.at<cv::Vec2f>(y, x);
      out.flow.at<cv::Vec2f>(y, x) = {s[0] - x, s[1] - y};
      if (!(g[0] >= 0 && g[1] >= 0 && g[0] <= w - 1 && g[1] <= h - 1)) out.valid.at<uint8_t>(y, x) = 0;
    }
  return out;
}

}  // namespace lfg::fusion
