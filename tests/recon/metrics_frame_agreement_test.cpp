// The photometric score's arithmetic on images whose PSNR and SSIM are known in closed form, the
// un-premultiplying split of a rendering, and the report's summary over hand-made frames.
#include <gtest/gtest.h>

#include <cmath>

#include "recon/error.h"
#include "recon/metrics/frame_agreement.h"

using namespace lfg;
using namespace lfg::metrics;

namespace {

cv::Mat textured(int width, int height) {
  cv::Mat m(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b((x * 7 + y * 3) % 200 + 20, (x * x + y) % 180 + 30, (y * 11) % 150 + 50);
  return m;
}

TEST(FrameAgreement, AnExactPictureScoresTheCapAndAUniformOffsetItsClosedFormPsnr) {
  const cv::Mat frame = textured(64, 40);
  const cv::Mat all(frame.size(), CV_8UC1, cv::Scalar(255));
  const ImageAgreement same = image_agreement(frame, all, frame);
  EXPECT_DOUBLE_EQ(same.psnr, 100.0);
  EXPECT_NEAR(same.ssim, 1.0, 1e-6);

  // Every channel 10 levels off: MSE 100, PSNR 10 log10(255^2 / 100) = 28.13 dB.
  const cv::Mat brighter = frame + cv::Scalar(10, 10, 10);
  const ImageAgreement off = image_agreement(brighter, all, frame);
  EXPECT_NEAR(off.psnr, 10 * std::log10(255.0 * 255.0 / 100.0), 1e-9);
  EXPECT_DOUBLE_EQ(off.psnr_covered, off.psnr);
  EXPECT_LT(off.ssim, 1.0);
  EXPECT_GT(off.ssim, 0.9) << "a small brightness offset keeps the structure";

  // A scrambled picture keeps the brightness but loses the structure.
  cv::Mat flipped;
  cv::flip(frame, flipped, -1);
  EXPECT_LT(image_agreement(flipped, all, frame).ssim, 0.5);
}

TEST(FrameAgreement, HolesCountAsTheFramesMeanColourAndWrongPointsCostMoreThanHoles) {
  const cv::Mat frame = textured(64, 40);
  cv::Mat right(frame.size(), CV_8UC1, cv::Scalar(0));
  right(cv::Rect(32, 0, 32, 40)).setTo(255);
  // Exact on the right half, nothing drawn on the left: the left half scores as the frame's mean colour.
  const ImageAgreement half = image_agreement(frame, right, frame);
  EXPECT_DOUBLE_EQ(half.psnr_covered, 100.0);
  const cv::Scalar mean = cv::mean(frame);
  double squared = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 32; ++x)
      for (int k = 0; k < 3; ++k) {
        const double d = frame.at<cv::Vec3b>(y, x)[k] - std::round(mean[k]);
        squared += d * d;
      }
  EXPECT_NEAR(half.psnr, 10 * std::log10(255.0 * 255.0 / (squared / (3.0 * frame.total()))), 1e-9);
  const cv::Mat all(frame.size(), CV_8UC1, cv::Scalar(255));
  EXPECT_GT(image_agreement(frame, all, frame).psnr, half.psnr + 10) << "drawing the left half right must pay";
  cv::Mat black_left = frame.clone();
  black_left(cv::Rect(0, 0, 32, 40)).setTo(cv::Scalar(0, 0, 0));
  const ImageAgreement wrong = image_agreement(black_left, all, frame);
  EXPECT_LT(wrong.psnr, half.psnr) << "drawing it wrong must cost more than leaving it out";
  EXPECT_LT(wrong.ssim, image_agreement(frame, all, frame).ssim);
  EXPECT_THROW(image_agreement(frame, cv::Mat(frame.size(), CV_8UC1, cv::Scalar(0)), frame), Error);
  EXPECT_THROW(image_agreement(frame(cv::Rect(0, 0, 10, 10)).clone(), right, frame), Error);
}

TEST(FrameAgreement, SplitUnpremultipliesAndCoversFromHalfAlpha) {
  cv::Mat rgba(1, 3, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = cv::Vec4b(100, 50, 0, 128);
  rgba.at<cv::Vec4b>(0, 1) = cv::Vec4b(60, 60, 60, 127);
  rgba.at<cv::Vec4b>(0, 2) = cv::Vec4b(0, 0, 0, 0);
  cv::Mat rgb, covered;
  split_rendering(rgba, rgb, covered);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(199, 100, 0));  // 100 * 255 / 128 rounded
  EXPECT_EQ(covered.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(covered.at<uint8_t>(0, 1), 0);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(covered.at<uint8_t>(0, 2), 0);
}

TEST(FrameAgreement, TheSummaryLeavesEmptyFramesOutAndComparesWithThePreviousFrame) {
  PhotometricReport r;
  auto add = [&](int k, double coverage, double psnr, bool previous, double previous_psnr) {
    FrameAgreement f;
    f.frame_index = k;
    f.coverage = coverage;
    f.scene = {psnr, psnr + 1, 0.5};
    f.has_previous = previous;
    f.previous = {previous_psnr, previous_psnr, 0.7};
    r.frames.push_back(f);
  };
  add(0, 0.8, 20, false, 0);
  add(1, 0.9, 14, true, 25);
  add(2, 0.005, 99, true, 1);  // empty: out of every mean
  add(3, 0.7, 30, true, 26);
  summarise(r);
  EXPECT_EQ(r.scored, 3);
  EXPECT_EQ(r.empty, 1);
  EXPECT_NEAR(r.mean_coverage, (0.8 + 0.9 + 0.005 + 0.7) / 4, 1e-12);
  EXPECT_NEAR(r.mean_psnr, 64.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(r.median_psnr, 20);
  EXPECT_NEAR(r.mean_psnr_covered, 64.0 / 3 + 1, 1e-12);
  EXPECT_EQ(r.compared, 2);
  EXPECT_DOUBLE_EQ(r.previous_mean_psnr, 25.5);
  EXPECT_DOUBLE_EQ(r.scene_mean_psnr_compared, 22);
  EXPECT_EQ(r.beats_previous, 1);
  EXPECT_EQ(r.worst, (std::vector<int>{1, 0, 3}));
  const auto j = photometric_report_json(r);
  EXPECT_TRUE(j["frames"][2]["psnr"].is_null());
  EXPECT_DOUBLE_EQ(j["scene"]["median_psnr"].get<double>(), 20);
}

}  // namespace
