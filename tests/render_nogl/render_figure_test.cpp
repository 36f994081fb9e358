// Paper-style figure grids (CPU): layout, colour maps, observed/future marking.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "recon/semantics.h"
#include "render/figure_grid.h"

namespace lfg::render {
namespace {

constexpr int kW = 16, kH = 8;

// A window of 2 observed and 1 future frame; the left half of every frame is near (2 m) road, the right
// half far (40 m) sky; the right half moves.
Prediction tiny_prediction() {
  Prediction p;
  p.width = kW;
  p.height = kH;
  p.observed = 2;
  p.future = 1;
  for (int i = 0; i < 3; ++i) {
    PredictedFrame f;
    f.frame_index = i;
    f.time = 0.5 * i;
    f.is_future = i == 2;
    f.predicted_from = f.is_future ? 1 : -1;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool near = x < kW / 2;
        const float z = near ? 2.0f : 40.0f;
        f.local_points.insert(f.local_points.end(), {0, 0, z});
        f.confidence.push_back(1);
        for (int c = 0; c < kNumClasses; ++c) f.semantics.push_back(c == (near ? 0 : 5) ? 0.9f : 0.01f);
        f.motion.push_back(near ? 0.0f : 1.0f);
        f.image.insert(f.image.end(), {100, 150, 200});
      }
    p.frames.push_back(f);
  }
  return p;
}

TEST(RenderFigure, GridHasOneRowPerFrameAndMarksTheFuture) {
  const Prediction pred = tiny_prediction();
  FigureOptions opt;
  opt.cell_width = 64;
  const cv::Mat fig = make_figure(pred, nullptr, nullptr, opt);
  ASSERT_EQ(fig.type(), CV_8UC3);
  const int cell_h = 64 * kH / kW;
  EXPECT_EQ(fig.cols, 118 + 4 * (64 + 6) + 6);  // label column + RGB, depth, semantics, motion
  EXPECT_GE(fig.rows, 26 + 3 * (cell_h + 6));
  // The future row (third) has a red dashed outline: its top-left border pixel of the RGB cell is red.
  const int future_y = 26 + 2 * (cell_h + 6);
  EXPECT_EQ(fig.at<cv::Vec3b>(future_y, 118), cv::Vec3b(235, 40, 40));
  // An observed row's cell border is the image itself (the RGB colour), not red.
  EXPECT_EQ(fig.at<cv::Vec3b>(26, 118), cv::Vec3b(100, 150, 200));
  // The semantic column shows the palette: road left, sky right.
  const int sem_x = 118 + 2 * (64 + 6);
  EXPECT_EQ(fig.at<cv::Vec3b>(26 + cell_h / 2, sem_x + 10), cv::Vec3b(128, 64, 128));
  EXPECT_EQ(fig.at<cv::Vec3b>(26 + cell_h / 2, sem_x + 54), cv::Vec3b(70, 130, 180));
}

TEST(RenderFigure, DepthNearIsWarmFarIsCold) {
  const Prediction pred = tiny_prediction();
  const cv::Mat d = depth_image(pred.frames[0], kW, kH, 2, 40);
  const cv::Vec3b near = d.at<cv::Vec3b>(4, 2), far = d.at<cv::Vec3b>(4, 14);
  EXPECT_GT(near[0], near[2]);  // red end of turbo
  EXPECT_GT(far[2], far[0]);    // blue end
  PredictedFrame invalid = pred.frames[0];
  invalid.local_points[2] = -1;  // a pixel with no depth stays black
  EXPECT_EQ(depth_image(invalid, kW, kH, 2, 40).at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
}

TEST(RenderFigure, ReferenceAddsColumnsAndMissingRgbIsAnError) {
  Prediction pred = tiny_prediction();
  FigureOptions opt;
  opt.cell_width = 64;
  const cv::Mat with_ref = make_figure(pred, nullptr, &pred, opt);
  EXPECT_EQ(with_ref.cols, 118 + 7 * (64 + 6) + 6);
  for (auto& f : pred.frames) f.image.clear();
  EXPECT_THROW(make_figure(pred, nullptr, nullptr, opt), Error);
  opt.window = 3;
  EXPECT_THROW(make_figure(tiny_prediction(), nullptr, nullptr, opt), Error);
}

}  // namespace
}  // namespace lfg::render
