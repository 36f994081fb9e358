// The road plane as the chain's yardstick (recon/fusion/ground_height.h, window_chain.h's
// ChainScale::Ground), against the analytic street: its camera rides 1.5 m above the ground plane.
#include <gtest/gtest.h>

#include <cmath>

#include "recon/error.h"
#include "recon/fusion/filters.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/ground_height.h"
#include "recon/fusion/window_chain.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

constexpr double kCameraHeight = 1.5;  // FixtureScene::camera: y = -1.5 over the ground y = 0

std::vector<uint8_t> usable(const Prediction& p, const PredictedFrame& f) {
  std::vector<uint8_t> keep;
  FilterCounts counts;
  filter_frame(f, p.width, p.height, FilterOptions{}, keep, counts);
  return keep;
}

TEST(FusionGround, TheRoadPlaneGivesTheCameraHeightInTheFramesOwnUnits) {
  const test::FixtureScene world;
  const Prediction gt = world.render();
  PredictedFrame frame = gt.frames[3];
  GroundFit fit = fit_ground(frame, gt.width, gt.height, usable(gt, frame));
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.height, kCameraHeight, 1e-4 * kCameraHeight);
  EXPECT_LT((fit.normal - Eigen::Vector3d(0, -1, 0)).norm(), 1e-4);
  EXPECT_GT(fit.inliers, 1000);

  // Units are the frame's: the same frame at 0.4 of the size has 0.4 of the height.
  for (float& x : frame.local_points) x *= 0.4f;
  fit = fit_ground(frame, gt.width, gt.height, usable(gt, frame));
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.height, 0.4 * kCameraHeight, 1e-4 * kCameraHeight);

  // Without semantics every usable lower pixel is a candidate, the cars' sides too: RANSAC keeps the road.
  frame = gt.frames[3];
  frame.semantics.clear();
  fit = fit_ground(frame, gt.width, gt.height, usable(gt, frame));
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.height, kCameraHeight, 0.01 * kCameraHeight);
}

TEST(FusionGround, AFrameWithoutAnUpFacingPlaneHasNoGround) {
  const test::FixtureScene world;
  const Prediction gt = world.render();
  PredictedFrame frame = gt.frames[0];
  // A wall 4 m ahead fills the image: its plane faces the camera, 90 degrees from the up axis.
  const Intrinsics& K = world.K;
  for (int v = 0; v < gt.height; ++v)
    for (int u = 0; u < gt.width; ++u) {
      float* x = &frame.local_points[3 * (static_cast<size_t>(v) * gt.width + u)];
      x[2] = 4;
      x[0] = (u - K.cx) / K.fx * 4;
      x[1] = (v - K.cy) / K.fy * 4;
    }
  std::fill(frame.confidence.begin(), frame.confidence.end(), 1.0f);
  frame.semantics.clear();
  EXPECT_FALSE(fit_ground(frame, gt.width, gt.height, usable(gt, frame)).ok);
  // Turned instead of refused (fit_ground_turned): the wall becomes a plane below the camera whose
  // normal is the largest tilt allowed (25 degrees by default) off the up axis, towards the camera.
  const GroundFit turned = fit_ground_turned(frame.local_points, nullptr, gt.width, gt.height, usable(gt, frame));
  ASSERT_TRUE(turned.ok);
  EXPECT_NEAR(std::acos(-turned.normal.y()) * 180 / M_PI, GroundOptions{}.max_tilt_deg, 1e-3);
  EXPECT_LT(turned.normal.z(), 0.0);  // towards the camera
  EXPECT_GT(turned.height, 0.0);
}

// Windows of three frames, stride two (the bundled model's N = 3), whose depth shrinks by 3 % per
// frame within each window while the cameras are right: a small model's error on real video. Chained
// on the overlap, each window inherits the previous window's last-frame shrink (0.97^2 a window); from
// the road, each window is measured afresh.
TEST(FusionChain, TheRoadSetsEachWindowsScaleWhereTheModelsDepthShrinksWithinAWindow) {
  const test::FixtureScene world;
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> truth;
  Prediction windows = test::cut_into_windows(gt, {3, 2, 0, 0, 0, 5}, &truth);
  const int count = windows.num_windows();
  ASSERT_EQ(count, 6);
  for (int w = 0; w < count; ++w) {
    int first = -1;
    for (auto& f : windows.frames) {
      if (f.window != w) continue;
      if (first < 0) first = f.frame_index;
      const float shrink = std::pow(0.97f, static_cast<float>(f.frame_index - first));
      for (float& x : f.local_points) x *= shrink;
      update_world_points(f);
    }
  }
  auto last_scale_error = [&](ChainScale from, double* ate) {
    FuseOptions o;
    o.chain.scale = from;
    FuseReport report;
    const Scene4D scene = fuse_prediction(windows, o, &report);
    EXPECT_EQ(report.chain_scale, to_string(from));
    EXPECT_EQ(report.ground_scaled_windows, from == ChainScale::Ground ? count - 1 : 0);
    *ate = test::trajectory_ate(test::observed_centres(scene), gt);
    const Sim3 s0 = test::scene_to_truth(scene, truth);
    const Sim3 expected = s0.inverse() * Sim3::from_matrix(truth[count - 1]);
    return std::abs(Sim3::from_matrix(scene.windows[count - 1].window_to_world).scale / expected.scale - 1);
  };
  double ate_overlap = 0, ate_ground = 0;
  const double overlap = last_scale_error(ChainScale::Overlap, &ate_overlap);
  const double ground = last_scale_error(ChainScale::Ground, &ate_ground);
  std::printf("[ shrinking depth ] last window's scale error: overlap %.3f, ground %.4f; ATE overlap %.3f m, ground %.3f m\n",
              overlap, ground, ate_overlap, ate_ground);
  EXPECT_GT(overlap, 0.2);  // 1 - 0.97^10 = 0.26
  EXPECT_LT(ground, 1e-3);
  EXPECT_LT(ate_ground, 0.25 * ate_overlap);
}

TEST(FusionChain, ChainScaleNamesParseAndUnknownOnesAreRefused) {
  EXPECT_EQ(parse_chain_scale("ground"), ChainScale::Ground);
  EXPECT_EQ(parse_chain_scale("overlap"), ChainScale::Overlap);
  EXPECT_EQ(to_string(ChainScale::Overlap), "overlap");
  EXPECT_THROW(parse_chain_scale("road"), Error);
}

}  // namespace
}  // namespace lfg::fusion
