// Guided flow (recon/fusion/dense_flow.h) on a known answer: a textured image whose right half moves
// 30 px between the frames, far more than its own texture's few-pixel structure, and whose left half
// stays. Given the true displacement as its guide, the flow is exact to a fraction of a pixel; the
// guide's errors are what DIS measures, so a guide 2 px off is corrected.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "recon/fusion/dense_flow.h"

namespace lfg::fusion {
namespace {

constexpr int kW = 160, kH = 96, kShift = 30;

// A smooth random texture (blurred noise), wider than the frame so the moving half can slide.
cv::Mat texture(int w, int h, unsigned seed) {
  cv::Mat noise(h, w, CV_8U);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  return noise;
}

struct Pair {
  cv::Mat first, second;
};

// The left half still; the right half (x >= kW / 2) seen kShift px further right in the second frame.
Pair shifted_pair() {
  const cv::Mat still = texture(kW, kH, 1), moving = texture(kW + kShift, kH, 2);
  Pair p{still.clone(), still.clone()};
  moving(cv::Rect(kShift, 0, kW / 2, kH)).copyTo(p.first(cv::Rect(kW / 2, 0, kW / 2, kH)));
  moving(cv::Rect(0, 0, kW / 2, kH)).copyTo(p.second(cv::Rect(kW / 2, 0, kW / 2, kH)));
  // In the first frame the right half shows moving[x - kW/2 + kShift]; in the second moving[x - kW/2]:
  // content at x in the first is at x + kShift in the second.
  return p;
}

cv::Mat guide_of(float right_shift, float error) {
  cv::Mat g(kH, kW, CV_32FC2);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) g.at<cv::Vec2f>(y, x) = {x + (x >= kW / 2 ? right_shift : 0.0f) + error, y + error};
  return g;
}

// Median |flow - truth| over the valid pixels well inside the moving half, and the valid share there.
std::pair<double, double> moving_half_error(const FlowField& f) {
  std::vector<double> e;
  int inside = 0;
  for (int y = 8; y < kH - 8; ++y)
    for (int x = kW / 2 + 8; x < kW - kShift - 8; ++x) {
      ++inside;
      if (!f.valid.at<uint8_t>(y, x)) continue;
      const cv::Vec2f d = f.flow.at<cv::Vec2f>(y, x);
      e.push_back(std::hypot(d[0] - kShift, d[1]));
    }
  if (e.empty()) return {1e9, 0};
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return {e[e.size() / 2], static_cast<double>(e.size()) / inside};
}

TEST(GuidedFlow, WithTheTrueGuideTheFlowIsExact) {
  const Pair p = shifted_pair();
  const auto [error, valid] = moving_half_error(guided_flow(p.first, p.second, guide_of(kShift, 0)));
  EXPECT_LT(error, 0.2);
  EXPECT_GT(valid, 0.9);
}

TEST(GuidedFlow, AGuideTwoPixelsOffIsCorrected) {
  const Pair p = shifted_pair();
  const auto [error, valid] = moving_half_error(guided_flow(p.first, p.second, guide_of(kShift, 2)));
  EXPECT_LT(error, 0.5);
  EXPECT_GT(valid, 0.8);
}

TEST(GuidedFlow, PixelsWhoseGuideLeavesTheFrameAreNotValid) {
  const Pair p = shifted_pair();
  const FlowField f = guided_flow(p.first, p.second, guide_of(kShift, 0));
  for (int y = 0; y < kH; ++y)
    for (int x = kW - kShift + 1; x < kW; ++x) EXPECT_FALSE(f.valid.at<uint8_t>(y, x)) << x << "," << y;
}

TEST(GuidedFlow, AGuideOfAnotherSizeIsRefused) {
  const Pair p = shifted_pair();
  EXPECT_THROW(guided_flow(p.first, p.second, cv::Mat(kH, kW / 2, CV_32FC2)), std::exception);
}

}  // namespace
}  // namespace lfg::fusion
