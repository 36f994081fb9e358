// NetworkView: frames of another aspect than the network's are centre-cropped or padded, never
// squashed, and source pixels, intrinsics and the image content all go through the same map.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "recon/error.h"
#include "recon/network_view.h"

namespace lfg {
namespace {

// KITTI odometry sequence camera 2 intrinsics (calib.txt P2), 1241x376 frames.
const Intrinsics kKitti{718.856f, 718.856f, 607.1928f, 185.2157f};

Eigen::Vector2d project(const Intrinsics& k, const Eigen::Vector3d& p) {
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

// Points in front of the camera that land inside the source frame and inside a crop's region.
std::vector<Eigen::Vector3d> street_points() {
  return {{0, 0, 10}, {-1.2, 1.5, 8}, {2.5, -0.4, 20}, {0.3, 1.2, 8}, {-0.8, -0.9, 40}};
}

// A Gaussian blob (sigma in source pixels) centred on a sub-pixel position of an 8-bit RGB frame.
cv::Mat blob_frame(int width, int height, const Eigen::Vector2d& centre, double sigma) {
  cv::Mat rgb(height, width, CV_8UC3, cv::Scalar::all(0));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double r2 = (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y());
      if (r2 > 25 * sigma * sigma) continue;
      const auto v = static_cast<uint8_t>(std::lround(255 * std::exp(-r2 / (2 * sigma * sigma))));
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v, v);
    }
  return rgb;
}

// Intensity-weighted centroid of the first channel.
Eigen::Vector2d centroid(const cv::Mat& rgb) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < rgb.rows; ++y)
    for (int x = 0; x < rgb.cols; ++x) {
      const double w = rgb.at<cv::Vec3b>(y, x)[0];
      sx += w * x;
      sy += w * y;
      sw += w;
    }
  return {sx / sw, sy / sw};
}

// Project with the source intrinsics, map the pixel; project with the mapped intrinsics: the same
// pixel (the map is affine per axis, so only rounding of floats differs: 1e-3 px). And the image:
// a blob drawn at the source projection lands, after the view's crop/pad and resize, at the
// mapped projection (0.1 network pixels: INTER_AREA's averaging and 8-bit quantisation).
void expect_intrinsics_follow(const NetworkView& view, const Intrinsics& source) {
  const Intrinsics mapped = view.to_network(source);
  for (const auto& p : street_points()) {
    SCOPED_TRACE("point " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()));
    const Eigen::Vector2d src = project(source, p);
    const Eigen::Vector2d net = project(mapped, p);
    EXPECT_LT((view.to_network(src) - net).norm(), 1e-3);
    EXPECT_LT((view.to_source(net) - src).norm(), 1e-3);
    const cv::Mat frame = blob_frame(view.source_width, view.source_height, src, 2.0 / view.scale_x());
    EXPECT_LT((centroid(view.apply(frame)) - net).norm(), 0.1);
  }
}

TEST(NetworkView, KittiFrameIsCroppedToTheNetworkAspectNotSquashed) {
  const NetworkView view = fit_network_view(1241, 376, 224, 126, AspectMode::Crop);
  EXPECT_EQ(view.kind, NetworkView::Kind::Crop);
  const int crop_width = static_cast<int>(std::lround(376.0 * 16 / 9));  // 668
  EXPECT_EQ(view.region, cv::Rect((1241 - crop_width) / 2, 0, crop_width, 376));
  EXPECT_EQ(view.region, cv::Rect(286, 0, 668, 376));
  // Square pixels stay square to within the rounding of the crop to whole pixels.
  EXPECT_NEAR(view.scale_x() / view.scale_y(), 1, 1e-3);
  EXPECT_EQ(view.apply(cv::Mat(376, 1241, CV_8UC3, cv::Scalar::all(9))).size(), cv::Size(224, 126));
  EXPECT_FALSE(view.is_padding(0, 0));
  expect_intrinsics_follow(view, kKitti);
}

TEST(NetworkView, FourByThreeIsCroppedTopAndBottomOrPaddedLeftAndRight) {
  const NetworkView crop = fit_network_view(640, 480, 224, 126, AspectMode::Crop);
  EXPECT_EQ(crop.region, cv::Rect(0, 60, 640, 360));  // 640 * 9/16 = 360 exactly
  EXPECT_DOUBLE_EQ(crop.scale_x(), 0.35);
  EXPECT_DOUBLE_EQ(crop.scale_y(), 0.35);
  const Intrinsics k{500, 500, 319.5f, 239.5f};  // principal point at the centre
  const Intrinsics kc = crop.to_network(k);
  EXPECT_NEAR(kc.fx, 175, 1e-4);
  EXPECT_NEAR(kc.cx, 111.5, 1e-4);  // the centre of 224 pixels
  EXPECT_NEAR(kc.cy, 62.5, 1e-4);   // the centre of 126
  expect_intrinsics_follow(crop, k);

  const NetworkView pad = fit_network_view(640, 480, 224, 126, AspectMode::Pad);
  EXPECT_EQ(pad.kind, NetworkView::Kind::Pad);
  EXPECT_EQ(pad.region, cv::Rect(-106, 0, 853, 480));  // round(480 * 16/9) = 853, 213 padded: 106 left, 107 right
  expect_intrinsics_follow(pad, k);
  const cv::Mat white = pad.apply(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255)));
  EXPECT_EQ(white.at<cv::Vec3b>(63, 0), cv::Vec3b(0, 0, 0));      // black bar
  EXPECT_EQ(white.at<cv::Vec3b>(63, 223), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(white.at<cv::Vec3b>(63, 112), cv::Vec3b(255, 255, 255));
  EXPECT_TRUE(pad.is_padding(0, 63));
  EXPECT_TRUE(pad.is_padding(223, 63));
  EXPECT_FALSE(pad.is_padding(112, 0));
  // The bars are 106 / 107 source pixels: 27.9 / 28.1 network pixels at 224/853.
  int bar = 0;
  while (pad.is_padding(bar, 63)) ++bar;
  EXPECT_EQ(bar, 28);
}

TEST(NetworkView, WidePaddedAndTallCropped) {
  const NetworkView pad = fit_network_view(1241, 376, 224, 126, AspectMode::Pad);
  EXPECT_EQ(pad.region, cv::Rect(0, -161, 1241, 698));  // round(1241 * 9/16) = 698
  expect_intrinsics_follow(pad, kKitti);
}

TEST(NetworkView, FramesOfTheNetworkAspectAreOnlyResized) {
  // The highway clip (960x540) and the synthetic demo clips (224x126) are 16:9 like 224x126.
  for (AspectMode mode : {AspectMode::Crop, AspectMode::Pad}) {
    const NetworkView highway = fit_network_view(960, 540, 224, 126, mode);
    EXPECT_EQ(highway.kind, NetworkView::Kind::Whole);
    EXPECT_EQ(highway.region, cv::Rect(0, 0, 960, 540));
    const NetworkView demo = fit_network_view(224, 126, 224, 126, mode);
    EXPECT_EQ(demo.kind, NetworkView::Kind::Whole);
    const cv::Mat frame(126, 224, CV_8UC3, cv::Scalar::all(3));
    EXPECT_EQ(demo.apply(frame).data, frame.data);  // not even copied
    const Intrinsics k{100, 100, 111.5f, 62.5f};
    EXPECT_EQ(demo.to_network(k).fx, k.fx);
    EXPECT_EQ(demo.to_network(k).cx, k.cx);
  }
  // LFG's 518x294 is 1.762, not 16:9: 9 columns of a 960x540 frame are cut, not squashed.
  EXPECT_EQ(fit_network_view(960, 540, 518, 294, AspectMode::Crop).region, cv::Rect(4, 0, 951, 540));
}

TEST(NetworkView, RecordedInThePredictionAndReadBack) {
  const NetworkView view = fit_network_view(1241, 376, 224, 126, AspectMode::Crop);
  Prediction p;
  p.width = 224;
  p.height = 126;
  p.options = nlohmann::json{{"hz", 10}, {"network_view", view.to_json()}}.dump();
  const NetworkView back = prediction_network_view(p, 1241, 376);
  EXPECT_EQ(back.kind, view.kind);
  EXPECT_EQ(back.region, view.region);
  EXPECT_EQ(back.width, 224);
  EXPECT_THROW(prediction_network_view(p, 960, 540), Error);  // another clip than the prediction's

  Prediction old;  // no view recorded (ground truth, older predictions): the whole frame resized
  old.width = 98;
  old.height = 56;
  const NetworkView whole = prediction_network_view(old, 196, 112);
  EXPECT_EQ(whole.kind, NetworkView::Kind::Whole);
  EXPECT_DOUBLE_EQ(whole.scale_x(), 0.5);

  EXPECT_THROW(NetworkView::from_json(nlohmann::json{{"kind", "squash"}}), Error);
  EXPECT_THROW(parse_aspect_mode("stretch"), Error);
  EXPECT_EQ(parse_aspect_mode("pad"), AspectMode::Pad);
}

}  // namespace
}  // namespace lfg
