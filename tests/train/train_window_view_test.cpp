// How real training windows are cut: centred on the camera's principal point (the rays term and the
// photometric warp assume it at the image's centre), and clips with a calib.txt hand the losses
// their camera's focal length at the network's size.
#include <gtest/gtest.h>

#include <cmath>

#include "recon/camera_calibration.h"
#include "recon/train/real_sources.h"
#include "recon/train/window_view.h"
#include "tests/common/test_support.h"
#include "tests/train/tiny_train_config.h"

namespace lfg::train {
namespace {

constexpr int kSourceW = 1226, kSourceH = 370, kW = 448, kH = 256;  // kitti-seq1's frames

// Where the principal point lands in the network image, against the image's centre.
Eigen::Vector2d offset_from_centre(const WindowView& v, const Intrinsics& camera) {
  const Intrinsics k = v.view.to_network(camera);
  return {k.cx - (kW - 1) * 0.5, k.cy - (kH - 1) * 0.5};
}

TEST(WindowView, TrainingCropsAreCentredOnThePrincipalPointAsFarAsTheFrameAllows) {
  const Intrinsics kitti{707.0912f, 707.0912f, 601.8873f, 183.1104f};  // kitti-seq1's calib.txt
  const NetworkView largest = fit_network_view(kSourceW, kSourceH, kW, kH, AspectMode::Crop);
  std::mt19937_64 rng(7);
  int fitted = 0;
  for (int i = 0; i < 200; ++i) {
    const WindowView v = random_window_view(kSourceW, kSourceH, kW, kH, kitti, rng);
    const cv::Rect& r = v.view.region;
    ASSERT_GE(r.x, 0);
    ASSERT_GE(r.y, 0);
    ASSERT_LE(r.x + r.width, kSourceW);
    ASSERT_LE(r.y + r.height, kSourceH);
    EXPECT_GE(r.width, static_cast<int>(kMinCropScale * largest.region.width));
    EXPECT_LE(r.width, largest.region.width);
    const Eigen::Vector2d d = offset_from_centre(v, kitti);
    // Half a source pixel of rounding, in network pixels; more only where the crop meets the frame's
    // edge (the principal point is 1.4 px above the frame's middle row: the tallest crops cannot
    // centre it vertically).
    const double rounding = 0.5 * v.view.scale_x() + 1e-3;
    EXPECT_LE(std::abs(d.x()), rounding);
    if (std::abs(d.y()) > rounding) {
      EXPECT_TRUE(r.y == 0 || r.y + r.height == kSourceH) << "off centre by " << d.y() << " px without meeting the edge";
    } else {
      ++fitted;
    }
  }
  EXPECT_GT(fitted, 100);  // most crops are more than 3 px shorter than the frame
}

TEST(WindowView, ACropOfAnUnknownCameraIsCentredOnTheFrame) {
  std::mt19937_64 rng(8);
  const Intrinsics centre{1, 1, (kSourceW - 1) * 0.5f, (kSourceH - 1) * 0.5f};
  for (int i = 0; i < 50; ++i) {
    const WindowView v = random_window_view(kSourceW, kSourceH, kW, kH, Intrinsics{}, rng);
    const Eigen::Vector2d d = offset_from_centre(v, centre);
    EXPECT_LE(std::abs(d.x()), 0.5 * v.view.scale_x() + 1e-3);
    EXPECT_LE(std::abs(d.y()), 0.5 * v.view.scale_y() + 1e-3);
  }
}

// kitti-seq1's windows carry its calib.txt's focal length as the network sees it (the crop's scale),
// the highway's, which has no calib, none.
TEST(WindowView, VideoWindowsOfAClipWithACalibFileCarryItsFocalLength) {
  const auto kitti = test::shared_dir() / "clips" / "kitti-seq1" / "image_l";
  const auto highway = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(kitti);
  LFG_REQUIRE_FILE(highway);
  const Intrinsics calib = read_projection_calib(find_calib_beside(kitti));
  const std::string config_text = tiny_train_config(
      "", R"("validation_clips": 0, "video_max_stride": 2, "mix": {"base": 0, "video": 1}, "videos": [")" +
              kitti.string() + R"("])");
  const auto source = make_video_source(parse_train_config(config_text, "kitti windows"));
  // Validation windows are predict's centre crop: the calib's focal length times its scale.
  const NetworkView centre = fit_network_view(kSourceW, kSourceH, 56, 42, AspectMode::Crop);
  ASSERT_GT(source->validation_count(), 0);
  EXPECT_NEAR(source->validation_sample(0).focal, calib.fx * centre.scale_x(), 1e-3);
  for (int step = 0; step < 20; ++step) {
    const double f = source->train_sample(step, 0).focal;
    EXPECT_GE(f, calib.fx * centre.scale_x() - 1e-3);
    EXPECT_LE(f, calib.fx * centre.scale_x() / kMinCropScale * 1.01);
  }
  std::string highway_text = config_text;
  highway_text.replace(highway_text.find(kitti.string()), kitti.string().size(), highway.string());
  EXPECT_EQ(make_video_source(parse_train_config(highway_text, "highway windows"))->train_sample(0, 0).focal, 0);
}

}  // namespace
}  // namespace lfg::train
