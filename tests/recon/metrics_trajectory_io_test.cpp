// Ground-truth trajectory files: KITTI and TUM files written here read back exactly, formats are told
// apart by content, TUM matches by time within half a frame step, every malformed file is one error
// naming the file, and the shared KITTI drive reads as its README says.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>

#include "recon/error.h"
#include "recon/metrics/scene_eval.h"
#include "recon/metrics/trajectory_io.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"

using namespace lfg;
using namespace lfg::metrics;
namespace fs = std::filesystem;

namespace {

// A turning, climbing drive: rotations about all axes, so no entry is trivially 0 or 1.
Eigen::Matrix4d test_pose(int k) {
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(0.05 * k, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.01 * k + 0.1, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.003 * k, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  pose.topRightCorner<3, 1>() = Eigen::Vector3d(0.3 * k * k / 10.0, -0.02 * k, 1.1 * k + 0.123456789);
  return pose;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path path = test::scratch_dir("trajectory_io") / name;
  std::ofstream(path) << text;
  return path;
}

std::string kitti_text(int n) {
  std::string text;
  char buf[64];
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix4d p = test_pose(k);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) {
        std::snprintf(buf, sizeof buf, "%.17g%s", p(r, c), r == 2 && c == 3 ? "\n" : " ");
        text += buf;
      }
  }
  return text;
}

std::string tum_line(double t, const Eigen::Matrix4d& p) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(p.topLeftCorner<3, 3>()));
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, p(0, 3), p(1, 3), p(2, 3), q.x(), q.y(),
                q.z(), q.w());
  return buf;
}

// The message of the lfg::Error that `f` throws ("" when none).
template <class F> std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::vector<TrajectoryFrame> frames_at(const std::vector<double>& times) {
  std::vector<TrajectoryFrame> frames;
  for (size_t k = 0; k < times.size(); ++k) frames.push_back({static_cast<int>(k), times[k], Eigen::Matrix4d::Identity()});
  return frames;
}

}  // namespace

TEST(MetricsTrajectoryIo, KittiFileReadsBackExactly) {
  const fs::path path = write_text("poses.txt", kitti_text(7));
  const std::vector<Eigen::Matrix4d> poses = read_kitti_poses(path);
  ASSERT_EQ(poses.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(poses[k], test_pose(k)) << "pose " << k;  // %.17g round-trips doubles
  const GroundTruth truth = load_ground_truth(path);
  EXPECT_EQ(truth.format, TruthFormat::Kitti);
  EXPECT_EQ(truth.file, path.string());
  ASSERT_EQ(truth.frame_index.size(), 7u);
  EXPECT_EQ(truth.frame_index[6], 6);
  // Line k is frame k, whatever the frames' times.
  std::vector<TrajectoryFrame> frames = frames_at({0.0, 0.4, 0.8});
  frames[1].frame_index = 4;
  frames[2].frame_index = 6;
  const auto matched = match_ground_truth(truth, frames);
  EXPECT_EQ(matched[1], test_pose(4));
  EXPECT_EQ(matched[2], test_pose(6));
  frames[2].frame_index = 7;
  const std::string e = error_of([&] { match_ground_truth(truth, frames); });
  EXPECT_EQ(e.rfind(path.string() + ": no pose for frame_index 7", 0), 0u) << e;
}

TEST(MetricsTrajectoryIo, TumFileReadsBackAndMatchesByTimeWithinHalfAStep) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n\n";
  for (int k = 0; k < 6; ++k) text += tum_line(0.1 * k + (k % 2 ? 0.02 : -0.01), test_pose(k));
  const fs::path path = write_text("traj.txt", text);
  const std::vector<TimedPose> poses = read_tum_trajectory(path);
  ASSERT_EQ(poses.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(poses[k].time, 0.1 * k + (k % 2 ? 0.02 : -0.01));
    EXPECT_EQ(Eigen::Vector3d(poses[k].cam_to_world.col(3).head(3)), Eigen::Vector3d(test_pose(k).col(3).head(3)));
    EXPECT_LT((poses[k].cam_to_world.topLeftCorner<3, 3>() - test_pose(k).topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(),
              1e-14);  // through a quaternion
  }
  const GroundTruth truth = load_ground_truth(path);
  ASSERT_EQ(truth.format, TruthFormat::Tum);
  // Frames every 0.1 s: each finds the pose within 0.05 s of it.
  const auto matched = match_ground_truth(truth, frames_at({0.0, 0.1, 0.2, 0.3, 0.4, 0.5}));
  for (int k = 0; k < 6; ++k) EXPECT_EQ(matched[k], poses[k].cam_to_world) << k;
  // A frame at 0.65 s has no pose within 0.05 s (the last is at 0.52 s).
  const std::string e = error_of([&] { match_ground_truth(truth, frames_at({0.45, 0.55, 0.65})); });
  EXPECT_EQ(e.rfind(path.string() + ": no pose within half a frame step", 0), 0u) << e;
}

TEST(MetricsTrajectoryIo, GroundTruthNpzGivesPosesByFrameIndexAndItsMaps) {
  SynthOptions o;
  o.seed = 3;
  o.frames = 4;
  o.width = 48;
  o.height = 32;
  const Prediction gt = render_synthetic_clip(o).gt;
  const fs::path path = test::scratch_dir("trajectory_io_npz") / "gt.npz";
  save_prediction(gt, path);
  const GroundTruth truth = load_ground_truth(path);
  EXPECT_EQ(truth.format, TruthFormat::GroundTruthNpz);
  ASSERT_TRUE(truth.prediction.has_value());
  ASSERT_EQ(truth.poses.size(), 4u);
  EXPECT_EQ(truth.poses[3].cam_to_world, gt.frames[3].cam_to_world.cast<double>());
  // A prediction is not ground truth.
  Prediction not_truth = gt;
  not_truth.kind = Prediction::Kind::Prediction;
  const fs::path pred_path = path.parent_path() / "pred.npz";
  save_prediction(not_truth, pred_path);
  const std::string e = error_of([&] { load_ground_truth(pred_path); });
  EXPECT_EQ(e, pred_path.string() + ": is a prediction (kind = \"prediction\"), not ground truth");
}

TEST(MetricsTrajectoryIo, MalformedFilesAreOneErrorNamingTheFile) {
  const std::string good = kitti_text(2);
  const std::string tum = tum_line(0, test_pose(0));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.txt", ""},
      {"comments_only.txt", "# nothing\n"},
      {"five_fields.txt", "1 2 3 4 5\n"},
      {"kitti_short_line.txt", good + "1 0 0 0 0 1 0 0 0 0 1\n"},
      {"kitti_not_a_number.txt", good + "1 0 0 0 0 1 0 0 0 0 one 0\n"},
      {"kitti_not_a_rotation.txt", good + "2 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"kitti_reflection.txt", "-1 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"kitti_gap.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n\n1 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"kitti_nan.txt", "1 0 0 nan 0 1 0 0 0 0 1 0\n"},
      {"tum_bad_quaternion.txt", tum + "0.1 0 0 0 0 0 0 2\n"},
      {"tum_time_goes_back.txt", tum + tum},
      {"tum_nine_fields.txt", tum + "0.1 0 0 0 0 0 0 1 7\n"},
      {"zip_garbage.npz", std::string("PK\x03\x04", 4) + "not really a zip"},
  };
  for (const auto& [name, text] : cases) {
    const fs::path path = write_text(name, text);
    const std::string e = error_of([&] { load_ground_truth(path); });
    EXPECT_EQ(e.rfind(path.string() + ":", 0), 0u) << name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << name << ": " << e;
  }
  const std::string missing = error_of([] { load_ground_truth("/nonexistent/poses.txt"); });
  EXPECT_EQ(missing, "/nonexistent/poses.txt: is not a file");
}

TEST(MetricsTrajectoryIo, SharedKittiDriveReadsAsDocumented) {
  const fs::path path = test::shared_dir() / "clips" / "kitti-seq1" / "poses.txt";
  LFG_REQUIRE_FILE(path);
  const GroundTruth truth = load_ground_truth(path);
  ASSERT_EQ(truth.format, TruthFormat::Kitti);
  ASSERT_EQ(truth.poses.size(), 51u);
  EXPECT_LT((truth.poses[0].cam_to_world - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  std::vector<Eigen::Matrix4d> poses;
  for (const TimedPose& p : truth.poses) poses.push_back(p.cam_to_world);
  const MotionSummary m = summarise_motion(poses, up_axis(poses));
  EXPECT_GT(m.path_length, 55.0);  // the README's "60 m"
  EXPECT_LT(m.path_length, 65.0);
  EXPECT_GT(poses.back()(2, 3), 50.0);  // forward is +z of the first camera
}
