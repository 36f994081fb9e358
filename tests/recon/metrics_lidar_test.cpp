// lfg4d eval --lidar: a prediction's depth against KITTI-format LiDAR PNGs, with known answers: one median
// scale for the clip, one per frame, the returns carried through the network view, and bad folders named.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "recon/error.h"
#include "recon/metrics/lidar_depth.h"
#include "tests/common/test_support.h"

namespace lfg::metrics {
namespace {
namespace fs = std::filesystem;

// An observed frame of W x H whose every pixel is DEPTH metres away (times an unknown scale).
PredictedFrame flat_frame(int index, int width, int height, float depth) {
  PredictedFrame f;
  f.frame_index = index;
  f.local_points.assign(3 * static_cast<size_t>(width) * height, 0.0f);
  for (size_t i = 0; i < f.local_points.size(); i += 3) f.local_points[i + 2] = depth;
  return f;
}

// A KITTI depth PNG of the source size with RETURNS returns of DEPTH metres in its lower rows.
void write_lidar(const fs::path& png, int width, int height, int returns, double depth) {
  cv::Mat raw(height, width, CV_16UC1, cv::Scalar(0));
  for (int k = 0; k < returns; ++k) raw.at<uint16_t>(height - 1 - k / width, k % width) = static_cast<uint16_t>(depth * 256);
  ASSERT_TRUE(cv::imwrite(png.string(), raw));
}

TEST(LidarDepth, OneScaleForTheClipAndOnePerFrameHaveKnownScores) {
  const fs::path dir = test::scratch_dir("lidar_known");
  // Source frames 64x32, the prediction 32x16 (the whole frame resized); frame 0 at half the LiDAR's
  // depth, frame 1 at 0.55 of it: the clip's median scale (from frame 0's three times more returns) is 2.
  write_lidar(dir / "0000000000.png", 64, 32, 96, 10.0);
  write_lidar(dir / "0000000001.png", 64, 32, 32, 20.0);
  Prediction p;
  p.width = 32;
  p.height = 16;
  p.frames = {flat_frame(0, 32, 16, 5.0f), flat_frame(1, 32, 16, 11.0f)};
  const LidarDepthReport r = evaluate_lidar_depth(p, dir);
  EXPECT_EQ(r.frames, 2);
  EXPECT_EQ(r.clip.pixels, 128);
  EXPECT_NEAR(r.clip_scale, 2.0, 1e-9);
  EXPECT_NEAR(r.clip.abs_rel, 32 * 0.1 / 128, 1e-6);  // frame 1: 22 m against 20
  EXPECT_NEAR(r.clip.delta1, 1.0, 1e-12);
  EXPECT_NEAR(r.per_frame.abs_rel, 0.0, 1e-6);
  EXPECT_NEAR(lidar_report_json(r)["one_scale_for_the_clip"]["abs_rel"].get<double>(), 0.025, 1e-6);
}

TEST(LidarDepth, AFolderWithoutDepthPngsOrOfTheWrongKindIsNamed) {
  const fs::path dir = test::scratch_dir("lidar_bad");
  Prediction p;
  p.width = 32;
  p.height = 16;
  p.frames = {flat_frame(0, 32, 16, 5.0f), flat_frame(1, 32, 16, 5.0f)};
  test::expect_file_error([&] { evaluate_lidar_depth(p, dir); }, dir.string());
  write_lidar(dir / "0000000000.png", 64, 32, 10, 10.0);
  const std::string few = test::expect_file_error([&] { evaluate_lidar_depth(p, dir); }, dir.string());
  EXPECT_NE(few.find("holds 1 depth PNGs"), std::string::npos) << few;
  ASSERT_TRUE(cv::imwrite((dir / "0000000001.png").string(), cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(9))));
  test::expect_file_error([&] { evaluate_lidar_depth(p, dir); }, (dir / "0000000001.png").string());
}

}  // namespace
}  // namespace lfg::metrics
