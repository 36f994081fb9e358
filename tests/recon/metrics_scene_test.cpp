// Whole-clip scoring on known answers: ground truth against itself (fused scene and chained
// prediction), a known Sim(3) of a trajectory, known perturbations with closed-form ATE and RPE, and
// the two baselines on trajectories where their scores are known exactly.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/metrics/clip_trajectory.h"
#include "recon/metrics/scene_eval.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"
#include "tests/recon/fusion_fixture.h"

using namespace lfg;
using namespace lfg::metrics;

namespace {

const Prediction& synthetic_truth() {
  static const Prediction gt = [] {
    SynthOptions o;
    o.seed = 12;
    o.frames = 10;
    o.width = 98;
    o.height = 56;
    return render_synthetic_clip(o).gt;
  }();
  return gt;
}

// The synthetic truth through its own gt.npz reader.
const GroundTruth& synthetic_truth_file() {
  static const GroundTruth truth = [] {
    const auto path = test::scratch_dir("metrics_scene") / "gt.npz";
    save_prediction(synthetic_truth(), path);
    return load_ground_truth(path);
  }();
  return truth;
}

Eigen::Matrix4d pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& c) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p.topLeftCorner<3, 3>() = r;
  p.topRightCorner<3, 1>() = c;
  return p;
}

// Frames of a hand-made trajectory at 10 Hz.
std::vector<TrajectoryFrame> frames_of(const std::vector<Eigen::Matrix4d>& poses) {
  std::vector<TrajectoryFrame> out;
  for (size_t k = 0; k < poses.size(); ++k) out.push_back({static_cast<int>(k), 0.1 * k, poses[k]});
  return out;
}

// A KITTI-like truth file for hand-made poses (kept in memory: the format's reader is tested apart).
GroundTruth truth_of(const std::vector<Eigen::Matrix4d>& poses) {
  GroundTruth t;
  t.file = "hand-made";
  t.format = TruthFormat::Kitti;
  for (size_t k = 0; k < poses.size(); ++k) {
    t.frame_index.push_back(static_cast<int>(k));
    t.poses.push_back({0.1 * k, poses[k]});
  }
  return t;
}

// A drive that turns left by 90 degrees over 12 frames while climbing a little (OpenCV axes, y down).
std::vector<Eigen::Matrix4d> turning_drive() {
  std::vector<Eigen::Matrix4d> poses;
  for (int k = 0; k < 12; ++k) {
    const double yaw = -M_PI / 2 * k / 11.0;  // about -y (down): negative is a left turn seen from above
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    poses.push_back(pose(r, Eigen::Vector3d(8 * (std::cos(yaw) - 1), -0.05 * k, -8 * std::sin(yaw))));
  }
  return poses;
}

}  // namespace

TEST(MetricsScene, FusedGroundTruthScoresZeroAgainstItself) {
  const Scene4D scene = fusion::fuse_prediction(synthetic_truth(), fusion::FuseOptions{});
  const SceneEvalReport r =
      evaluate_whole_clip(scene_trajectory(scene), synthetic_truth_file(), "scene", "scene", &scene.static_cloud);
  EXPECT_EQ(r.frames, 10);
  EXPECT_EQ(r.prediction.trajectory.pairs, 9);
  // Float poses: 1e-4 m on a ~10 m drive; 1e-3 degrees.
  EXPECT_LT(r.prediction.trajectory.ate, 1e-4);
  EXPECT_LT(r.prediction.trajectory.rpe_rot_deg, 1e-3);
  EXPECT_LT(r.prediction.trajectory.rpe_trans, 1e-4);
  EXPECT_NEAR(r.prediction.alignment.scale, 1.0, 1e-5);
  EXPECT_GT(r.truth.path_length, 1.0);
  EXPECT_NEAR(r.prediction.motion.path_length / r.truth.path_length, 1.0, 1e-4);
  EXPECT_NEAR(r.prediction.motion.heading_net_deg, r.truth.heading_net_deg, 1e-3);
  EXPECT_NEAR(r.prediction.motion.end_rotation_deg, r.truth.end_rotation_deg, 1e-3);
  // The fused cloud lies on the true surface and covers it. At 98x56 a voxel (0.005 x median depth) is
  // smaller than a pixel's footprint, so most fused points are single true points: medians ~1e-7.
  ASSERT_TRUE(r.cloud.valid);
  EXPECT_GT(r.cloud.fused_points, 1000u);
  EXPECT_LT(r.cloud.accuracy, 1e-3);
  EXPECT_LT(r.cloud.completeness, 1e-3);
  EXPECT_NEAR(r.cloud.accuracy_abs, r.cloud.accuracy * r.cloud.median_depth, 1e-12);
  // Both baselines are worse than a perfect trajectory on a drive that moves.
  EXPECT_GT(r.zero_motion.trajectory.ate, 0.1);
  EXPECT_GT(r.constant_velocity.trajectory.ate, r.prediction.trajectory.ate);
  EXPECT_TRUE(r.notes.empty());
}

TEST(MetricsScene, CloudLiftedOffAPlaneScoresTheLiftBothWays) {
  // Truth: one frame seeing the plane y = 0 as a 20x10 grid of spacing 0.1 at depths 2..2.95 (median
  // 2.5); 10 moving pixels far off the plane and 10 sky pixels (conf 0) that must not count as surface.
  Prediction truth;
  truth.kind = Prediction::Kind::GroundTruth;
  truth.width = 20;
  truth.height = 11;
  PredictedFrame f;
  f.frame_index = 4;
  f.local_points.assign(3 * truth.pixels(), 1);
  f.world_points.assign(3 * truth.pixels(), 0);
  f.confidence.assign(truth.pixels(), 1);
  f.motion.assign(truth.pixels(), 0);
  PointCloud fused;
  const float lift = 0.03f;
  for (int v = 0; v < truth.height; ++v)
    for (int u = 0; u < truth.width; ++u) {
      const size_t i = static_cast<size_t>(v * truth.width + u);
      f.local_points[3 * i + 2] = 2 + 0.05f * static_cast<float>(u);
      const Eigen::Vector3f p(0.1f * static_cast<float>(u), 0, 0.1f * static_cast<float>(v));
      if (v == 10) {  // the extra row: moving on even columns, sky on odd ones
        Eigen::Map<Eigen::Vector3f>(&f.world_points[3 * i]) = Eigen::Vector3f(50, 50, 50);
        (u % 2 ? f.confidence[i] : f.motion[i]) = u % 2 ? 0.0f : 1.0f;
        continue;
      }
      Eigen::Map<Eigen::Vector3f>(&f.world_points[3 * i]) = p;
      fused.push_back(p + Eigen::Vector3f(0, lift, 0), {0, 0, 0}, 0, 1);
    }
  truth.frames.push_back(f);
  // The fused cloud in another frame, with the similarity that takes it back.
  Sim3 to_truth;
  to_truth.scale = 2;
  to_truth.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  to_truth.translation = Eigen::Vector3d(1, 2, 3);
  for (Eigen::Vector3f& p : fused.position)
    p = (to_truth.rotation.transpose() * (p.cast<double>() - to_truth.translation) / to_truth.scale).cast<float>();
  const CloudScores c = score_static_cloud(fused, to_truth, truth, {4});
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.surface_points, 200u);
  EXPECT_EQ(c.fused_points, 200u);
  EXPECT_NEAR(c.median_depth, 2.5, 1e-6);
  EXPECT_NEAR(c.accuracy_abs, lift, 1e-5);  // straight above: the next grid point is sqrt(0.03^2 + 0.1^2) away
  EXPECT_NEAR(c.completeness_abs, lift, 1e-5);
  EXPECT_NEAR(c.accuracy, lift / 2.5, 1e-5);
  // Frames not scored contribute no surface.
  EXPECT_FALSE(score_static_cloud(fused, to_truth, truth, {3}).valid);
}

TEST(MetricsScene, ChainedWindowsOfGroundTruthScoreZero) {
  // Overlapping windows, each moved by its own random similarity: chaining must undo them.
  test::WindowCut cut;
  cut.size = 5;
  cut.stride = 3;
  cut.future = 2;  // predicted frames are not on the trajectory
  const Prediction windows = test::cut_into_windows(synthetic_truth(), cut);
  ASSERT_GT(windows.num_windows(), 2);
  const fusion::FuseOptions o;
  const std::vector<TrajectoryFrame> trajectory = chained_trajectory(windows, o.filter, o.chain);
  ASSERT_EQ(trajectory.size(), 10u);  // one per source frame
  const SceneEvalReport r = evaluate_whole_clip(trajectory, synthetic_truth_file(), "pred", "prediction", nullptr);
  EXPECT_LT(r.prediction.trajectory.ate, 1e-3 * r.truth.path_length);
  EXPECT_LT(r.prediction.trajectory.rpe_rot_deg, 0.01);
  EXPECT_NEAR(r.prediction.motion.path_length / r.truth.path_length, 1.0, 1e-3);
  EXPECT_FALSE(r.cloud.valid);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("need a scene folder"), std::string::npos);
}

TEST(MetricsScene, KnownSimilarityOfTheTrajectoryScoresZero) {
  const std::vector<Eigen::Matrix4d> truth = turning_drive();
  Sim3 s;
  s.scale = 0.04;
  s.rotation = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  s.translation = Eigen::Vector3d(3, -7, 11);
  std::vector<Eigen::Matrix4d> moved;
  for (const auto& p : truth) moved.push_back(s.apply(p));
  const SceneEvalReport r = evaluate_whole_clip(frames_of(moved), truth_of(truth), "moved", "prediction", nullptr);
  EXPECT_LT(r.prediction.trajectory.ate, 1e-9);
  EXPECT_LT(r.prediction.trajectory.rpe_trans, 1e-9);
  EXPECT_LT(r.prediction.trajectory.rpe_rot_deg, 1e-5);
  EXPECT_NEAR(r.prediction.alignment.scale, 1 / 0.04, 1e-7);
  EXPECT_NEAR(r.prediction.motion.path_length, r.truth.path_length, 1e-9);
  // The truth turns left by 90 degrees: yaw about up (-y) is +90, every step positive.
  EXPECT_NEAR(r.truth.heading_net_deg, 90, 1e-9);
  EXPECT_NEAR(r.truth.heading_abs_deg, 90, 1e-9);
  EXPECT_NEAR(r.truth.end_rotation_deg, 90, 1e-9);
  EXPECT_NEAR(r.prediction.motion.heading_net_deg, 90, 1e-6);
  EXPECT_NEAR(r.prediction.motion.end_rotation_deg, 90, 1e-6);
  EXPECT_LT((r.up - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(MetricsScene, KnownPerturbationsGiveTheirClosedFormErrors) {
  // Centres on a zigzag in the x-z plane; the estimate moves them by +-d along y with a sign pattern
  // orthogonal to the centres' offsets, so the Sim(3) fit keeps R = I, t = (1 - s) mean and shrinks
  // by s = a / (a + d^2), a = mean squared spread: ATE^2 = a d^2 / (a + d^2).
  const double x[8] = {1, 1, -1, -1, 1, 1, -1, -1}, sign[8] = {1, -1, -1, 1, 1, -1, -1, 1}, d = 0.1;
  std::vector<Eigen::Matrix4d> truth, estimate;
  for (int k = 0; k < 8; ++k) {
    truth.push_back(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x[k], 0, k)));
    estimate.push_back(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x[k], sign[k] * d, k)));
  }
  const double a = 1 + 5.25;  // var(x) + var(0..7)
  const WholeClipScores s = score_whole_clip(estimate, truth, up_axis(truth));
  EXPECT_NEAR(s.trajectory.ate, std::sqrt(a * d * d / (a + d * d)), 1e-12);
  EXPECT_NEAR(s.alignment.scale, a / (a + d * d), 1e-12);

  // One interior camera turned by 2 degrees: its two pairs each carry 2 degrees, the centres are exact.
  std::vector<Eigen::Matrix4d> turned = truth;
  turned[3].topLeftCorner<3, 3>() = Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const WholeClipScores t = score_whole_clip(turned, truth, up_axis(truth));
  EXPECT_LT(t.trajectory.ate, 1e-12);
  EXPECT_NEAR(t.trajectory.rpe_rot_deg, 2.0 * 2 / 7, 1e-5);  // acos near 1 keeps ~1e-6 degrees
  EXPECT_NEAR(t.motion.heading_abs_deg, 4.0, 1e-9);  // there and back
  EXPECT_NEAR(t.motion.heading_net_deg, 0.0, 1e-9);
}

TEST(MetricsScene, BaselinesScoreTheirKnownAnswers) {
  // A constant-speed straight truth along its own optical axis, in an arbitrary orientation.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const int n = 9;
  const double speed = 1.3;  // per frame
  std::vector<Eigen::Matrix4d> truth, wobbly;
  for (int k = 0; k < n; ++k) {
    truth.push_back(pose(r, Eigen::Vector3d(5, 1, -2) + speed * k * r.col(2)));
    // The scored trajectory only lends the baselines its first pose and its times.
    wobbly.push_back(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.01 * k * k, 0, 0.1 * k)));
  }
  const SceneEvalReport rep = evaluate_whole_clip(frames_of(wobbly), truth_of(truth), "wobbly", "prediction", nullptr);
  const WholeClipScores& cv = rep.constant_velocity;
  EXPECT_LT(cv.trajectory.ate, 1e-9);
  EXPECT_LT(cv.trajectory.rpe_trans, 1e-9);
  EXPECT_LT(cv.trajectory.rpe_rot_deg, 1e-5);
  EXPECT_NEAR(cv.motion.path_length, speed * (n - 1), 1e-9);
  EXPECT_NEAR(cv.alignment.scale, speed / 0.1, 1e-7);  // 0.1 s per frame
  // Zero motion: ATE = RMS of the true centres about their mean = speed * sqrt((n^2 - 1) / 12); scale 1,
  // so each step's translation error is the true step.
  const WholeClipScores& zero = rep.zero_motion;
  EXPECT_NEAR(zero.trajectory.ate, speed * std::sqrt((n * n - 1) / 12.0), 1e-9);
  EXPECT_NEAR(zero.trajectory.rpe_trans, speed, 1e-9);
  EXPECT_EQ(zero.alignment.scale, 1.0);
  EXPECT_EQ(zero.motion.path_length, 0.0);
  EXPECT_NEAR(rep.truth.path_length, speed * (n - 1), 1e-9);
}

TEST(MetricsScene, RotationAngleIsExactForSmallAndLargeAngles) {
  // acos of the trace would give 1e-6 degrees as ~1.2e-6 (the trace rounds to 3 - 3e-16).
  for (const double degrees : {1e-6, 0.087, 2.0, 90.0, 179.0}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d(1, 2, -3).normalized()).toRotationMatrix();
    EXPECT_NEAR(rotation_angle_deg(r), degrees, 1e-12 * std::max(1.0, degrees)) << degrees;
  }
}

TEST(MetricsScene, FewerThanThreeFramesIsAnErrorNamingTheSource) {
  const std::vector<Eigen::Matrix4d> truth = turning_drive();
  const std::vector<Eigen::Matrix4d> two(truth.begin(), truth.begin() + 2);
  try {
    evaluate_whole_clip(frames_of(two), truth_of(truth), "short.npz", "prediction", nullptr);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "short.npz: has 2 observed frame(s); whole-clip scoring needs at least 3");
  }
}
