// Window chaining and static fusion against the analytic street's ground truth.
#include <gtest/gtest.h>

#include <set>

#include <Eigen/Geometry>
#include <random>

#include "recon/fusion/fuse.h"
#include "recon/fusion/point_index.h"
#include "recon/fusion/sim3.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

using test::FixtureScene;

Sim3 random_sim3(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Sim3 s;
  s.scale = std::exp(u(rng));
  s.rotation = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  s.translation = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10;
  return s;
}

TEST(FusionSim3, UmeyamaRecoversAKnownSimilarity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  const Sim3 truth = random_sim3(rng);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 50; ++i) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.push_back(truth(src.back()));
  }
  Sim3 fit;
  ASSERT_TRUE(umeyama(src, dst, nullptr, true, fit));
  EXPECT_NEAR(fit.scale, truth.scale, 1e-9);
  EXPECT_LT((fit.rotation - truth.rotation).norm(), 1e-9);
  EXPECT_LT((fit.translation - truth.translation).norm(), 1e-8);
  EXPECT_LT((Sim3::from_matrix(truth.matrix()).translation - truth.translation).norm(), 1e-4);
  const Sim3 id = truth * truth.inverse();
  EXPECT_NEAR(id.scale, 1, 1e-12);
  EXPECT_LT(id.translation.norm(), 1e-9);
  // Collinear points leave the rotation about their line free: refused.
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(umeyama(line, line, nullptr, true, fit));
}

TEST(FusionSim3, RobustFitIgnoresFortyPercentOutliers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 5);
  std::normal_distribution<double> noise(0, 0.01);
  const Sim3 truth = random_sim3(rng);
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> w, depth;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng) + 12);
    src.push_back(p);
    Eigen::Vector3d q = truth(p) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * truth.scale;
    if (i % 5 < 2) q += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3 * truth.scale;  // 40 % gross outliers
    dst.push_back(q);
    w.push_back(1);
    depth.push_back(12 * truth.scale);
  }
  const auto fit = fit_sim3_robust(src, dst, w, depth);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.transform.scale / truth.scale, 1, 2e-3);
  EXPECT_LT((fit.transform.rotation - truth.rotation).norm(), 2e-3);
  EXPECT_LT((fit.transform.translation - truth.translation).norm() / truth.scale, 0.02);
  EXPECT_NEAR(fit.inliers, 3000, 150);
  // The plain weighted fit is dragged away by the same outliers: the robust path matters.
  Sim3 plain;
  ASSERT_TRUE(umeyama(src, dst, nullptr, true, plain));
  EXPECT_GT((plain.translation - truth.translation).norm() / truth.scale, 0.05);
}

struct StaticError {
  double accuracy_mean = 0;      // fused point -> true static surface
  double completeness_mean = 0;  // true static surface sample -> nearest fused point
};

// Fused cloud brought into the truth frame by the recovered window 0 similarity.
StaticError static_error(const Scene4D& scene, const Prediction& gt, const FixtureScene& world, const Sim3& world_to_truth) {
  StaticError e;
  std::vector<Eigen::Vector3f> fused;
  for (const auto& p : scene.static_cloud.position) fused.push_back(world_to_truth(p.cast<double>()).cast<float>());
  for (const auto& p : fused) e.accuracy_mean += world.static_surface_distance(p);
  e.accuracy_mean /= fused.size();
  const PointIndex index(fused);
  size_t count = 0;
  for (const auto& f : gt.frames)
    for (size_t i = 0; i < gt.pixels(); i += 7) {
      if (f.confidence[i] == 0 || f.motion[i] > 0.5f) continue;
      const Eigen::Map<const Eigen::Vector3f> p(&f.world_points[3 * i]);
      uint32_t j;
      float d2;
      index.nearest(p, j, d2);
      e.completeness_mean += std::sqrt(d2);
      ++count;
    }
  e.completeness_mean /= count;
  return e;
}

TEST(FusionChain, ExactWindowsUnderRandomSimilaritiesFuseToTheTruth) {
  const FixtureScene world;
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> truth;
  const Prediction windows = test::cut_into_windows(gt, {6, 4, 0, 0, 0, 11}, &truth);
  ASSERT_EQ(windows.num_windows(), 3);
  FuseReport report;
  const Scene4D scene = fuse_prediction(windows, {}, &report);
  ASSERT_EQ(scene.windows.size(), 3u);
  // Window w in the world frame (= window 0's) relative to window 0: S_0^-1 S_w exactly.
  const Sim3 s0 = test::scene_to_truth(scene, truth);
  for (int w = 1; w < 3; ++w) {
    const Sim3 expected = s0.inverse() * Sim3::from_matrix(truth[w]);
    const Sim3 got = Sim3::from_matrix(scene.windows[w].window_to_world);
    EXPECT_NEAR(got.scale / expected.scale, 1, 1e-4) << "window " << w;
    EXPECT_LT((got.rotation - expected.rotation).norm(), 1e-4) << "window " << w;
    EXPECT_GT(scene.windows[w].correspondences, 1000);
    EXPECT_LT(scene.windows[w].residual, 1e-3 * s0.inverse().scale);
  }
  EXPECT_EQ(scene.cameras.size(), 12u);  // each observed frame once
  const double ate = test::trajectory_ate(test::observed_centres(scene), gt);
  EXPECT_LT(ate, 1e-3);  // metres over a 5.5 m path

  const auto err = static_error(scene, gt, world, s0);
  const double voxel = scene.voxel_size * s0.scale;  // in metres
  EXPECT_LT(err.accuracy_mean, 0.05 * voxel) << "voxel " << voxel;
  EXPECT_LT(err.completeness_mean, 1.0 * voxel);
  EXPECT_EQ(report.observed.non_finite, 0u);
  EXPECT_GT(report.observed.low_confidence, 0u);  // the sky above the horizon has confidence 0
  std::printf("[ exact ] voxel %.3f m, ATE %.2e m, accuracy %.2e m (%.4f voxel), completeness %.4f m (%.3f voxel), %zu points\n",
              voxel, ate, err.accuracy_mean, err.accuracy_mean / voxel, err.completeness_mean, err.completeness_mean / voxel,
              scene.static_cloud.size());
}

TEST(FusionChain, NoisyWindowsWithOutliersStayAligned) {
  const FixtureScene world;
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> truth;
  // 1 % depth noise on every pixel, 10 % of the pixels with their depth scaled by U(0.3, 3).
  const Prediction windows = test::cut_into_windows(gt, {6, 4, 0, 0.01f, 0.10f, 13}, &truth);
  // The overlap fit sees every usable pixel of the shared frames; the road plane only the lower image's
  // road, so its scale is noisier (about 0.5 % a frame here) but carries no error from window to window.
  for (const auto& [from, scale_tolerance] : {std::pair{ChainScale::Overlap, 5e-3}, std::pair{ChainScale::Ground, 1e-2}}) {
    FuseOptions o;
    o.chain.scale = from;
    const Scene4D scene = fuse_prediction(windows, o);
    const Sim3 s0 = test::scene_to_truth(scene, truth);
    double worst_scale = 0;
    for (int w = 1; w < 3; ++w) {
      const Sim3 expected = s0.inverse() * Sim3::from_matrix(truth[w]);
      const Sim3 got = Sim3::from_matrix(scene.windows[w].window_to_world);
      worst_scale = std::max(worst_scale, std::abs(got.scale / expected.scale - 1));
      EXPECT_LT((got.rotation - expected.rotation).norm(), 5e-3) << "window " << w;
    }
    EXPECT_LT(worst_scale, scale_tolerance) << to_string(from);
    const double ate = test::trajectory_ate(test::observed_centres(scene), gt);
    EXPECT_LT(ate, 0.02) << to_string(from);  // metres
    const auto err = static_error(scene, gt, world, s0);
    const double voxel = scene.voxel_size * s0.scale;
    // The per-pixel 3D noise is about 0.2 m at the clip's depths; averaging in voxels halves it at least.
    EXPECT_LT(err.accuracy_mean, 0.12) << to_string(from);
    std::printf("[ noisy, %s scale ] 1%% depth noise + 10%% outliers: scale error %.2e, ATE %.4f m, accuracy %.4f m (%.2f voxel), "
                "completeness %.4f m\n",
                to_string(from).c_str(), worst_scale, ate, err.accuracy_mean, err.accuracy_mean / voxel, err.completeness_mean);
  }
}

// Two windows whose depths of the shared frames disagree (the next window sees the scene tilted by 2
// degrees about the shared camera, as a model's steeper ground plane does) while both windows agree on
// the shared camera: the chain takes its rotation from that camera, so the tilt does not become a
// rotation between windows (a fit on the points alone turns it into one, and kitti-seq1's 25 windows
// accumulated 7.8 degrees that way against the truth's 1.3).
TEST(FusionChain, TheSharedCameraSetsTheRotationWhenDepthsDisagree) {
  const FixtureScene world;
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> truth;
  Prediction windows = test::cut_into_windows(gt, {6, 4, 0, 0, 0, 11}, &truth);
  ASSERT_EQ(windows.num_windows(), 3);
  std::set<int> in_window0;
  for (const auto* f : windows.window_frames(0)) in_window0.insert(f->frame_index);
  const double tilt = 2.0 * M_PI / 180;
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(static_cast<float>(tilt), Eigen::Vector3f::UnitX()).toRotationMatrix();
  const PredictedFrame* pivot = nullptr;
  for (auto& f : windows.frames) {
    if (f.window != 1 || f.is_future || !in_window0.count(f.frame_index)) continue;
    if (!pivot) pivot = &f;
    const Eigen::Vector3f c = pivot->cam_to_world.topRightCorner<3, 1>();
    for (size_t i = 0; i < f.world_points.size(); i += 3) {
      Eigen::Map<Eigen::Vector3f> p(&f.world_points[i]);
      p = c + turn * (p - c);
    }
  }
  ASSERT_NE(pivot, nullptr) << "windows 0 and 1 share observed frames";
  const Scene4D scene = fuse_prediction(windows, {});
  const Sim3 s0 = test::scene_to_truth(scene, truth);
  const Sim3 expected = s0.inverse() * Sim3::from_matrix(truth[1]);
  const Sim3 got = Sim3::from_matrix(scene.windows[1].window_to_world);
  const double angle = Eigen::AngleAxisd(got.rotation * expected.rotation.transpose()).angle();
  EXPECT_LT(angle, 0.05 * tilt) << "window 1 is turned by " << angle * 180 / M_PI << " degrees";
  EXPECT_NEAR(got.scale / expected.scale, 1, 1e-3);
}

}  // namespace
}  // namespace lfg::fusion
