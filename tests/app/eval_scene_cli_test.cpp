// `lfg4d eval` whole-clip mode end to end: a fused gt.npz scene and the chained gt.npz score zero
// against gt.npz, a KITTI poses file and a TUM trajectory; the modes' flags are checked; a malformed
// ground truth is one line naming it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/prediction_io.h"
#include "tests/common/test_support.h"

using namespace lfg;
namespace fs = std::filesystem;

namespace {

int run(const std::string& args, std::string* output = nullptr) {
  return test::run_command(test::lfg4d_binary().string() + " " + args, output);
}

// stdout only (logs go to stderr), parsed.
nlohmann::json run_json(const std::string& args) {
  std::string output;
  EXPECT_EQ(run(args + " --json 2>/dev/null", &output), 0) << output;
  return nlohmann::json::parse(output, nullptr, false);
}

struct Fixture {
  fs::path dir, gt, scene;
};

// A 10-frame synthetic clip and its ground truth fused into a scene folder.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dir = test::scratch_dir("eval_scene_cli");
    x.gt = x.dir / "synth" / "gt.npz";
    x.scene = x.dir / "scene";
    std::string output;
    EXPECT_EQ(run("synth --seed 8 --frames 10 --hz 10 --frame-size 98x56 --out " + (x.dir / "synth").string(), &output), 0) << output;
    EXPECT_EQ(run("fuse --pred " + x.gt.string() + " --no-export --out " + x.scene.string(), &output), 0) << output;
    return x;
  }();
  return f;
}

void expect_zero(const nlohmann::json& j) {
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["mode"], "whole_clip");
  EXPECT_EQ(j["frames"], 10);
  const auto& p = j["trajectories"]["prediction"];
  EXPECT_LT(p["ate"].get<double>(), 1e-4);  // float poses (TUM: text floats)
  EXPECT_LT(p["rpe_rot_deg"].get<double>(), 1e-2);
  EXPECT_NEAR(p["path_ratio"].get<double>(), 1.0, 1e-4);
  EXPECT_GT(j["trajectories"]["zero_motion"]["ate"].get<double>(), 0.1);
  EXPECT_TRUE(j["trajectories"]["constant_velocity"]["ate"].is_number());
}

}  // namespace

TEST(EvalSceneCli, GroundTruthSceneScoresZeroAgainstGtNpz) {
  const Fixture& f = fixture();
  const nlohmann::json j = run_json("eval --scene " + f.scene.string() + " --gt " + f.gt.string());
  expect_zero(j);
  EXPECT_EQ(j["source_kind"], "scene");
  EXPECT_EQ(j["ground_truth_format"], "gt.npz");
  EXPECT_LT(j["static_cloud"]["accuracy"].get<double>(), 0.02);
  EXPECT_LT(j["static_cloud"]["completeness"].get<double>(), 0.02);
  std::string table;
  ASSERT_EQ(run("eval --scene " + f.scene.string() + " --gt " + f.gt.string() + " 2>/dev/null", &table), 0) << table;
  EXPECT_NE(table.find("ATE (RMSE, truth units)"), std::string::npos) << table;
  EXPECT_NE(table.find("const velocity"), std::string::npos) << table;
}

TEST(EvalSceneCli, ChainedPredictionScoresZeroWithoutACloud) {
  const Fixture& f = fixture();
  const nlohmann::json j = run_json("eval --pred " + f.gt.string() + " --whole-clip --gt " + f.gt.string());
  expect_zero(j);
  EXPECT_EQ(j["source_kind"], "prediction");
  EXPECT_TRUE(j["static_cloud"]["accuracy"].is_null());
  ASSERT_EQ(j["notes"].size(), 1u);
}

TEST(EvalSceneCli, KittiAndTumGroundTruthOfTheSamePoses) {
  const Fixture& f = fixture();
  const Prediction gt = load_prediction(f.gt);
  std::ofstream kitti(f.dir / "poses.txt"), tum(f.dir / "tum.txt");
  kitti.precision(9);
  char buf[512];
  for (const PredictedFrame& frame : gt.frames) {
    const Eigen::Matrix4d p = frame.cam_to_world.cast<double>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) kitti << p(r, c) << (r == 2 && c == 3 ? "\n" : " ");
    const Eigen::Quaterniond q(Eigen::Matrix3d(p.topLeftCorner<3, 3>()));
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", frame.time, p(0, 3), p(1, 3), p(2, 3), q.x(),
                  q.y(), q.z(), q.w());
    tum << buf;
  }
  kitti.close();
  tum.close();
  const nlohmann::json k = run_json("eval --scene " + f.scene.string() + " --gt " + (f.dir / "poses.txt").string());
  expect_zero(k);
  EXPECT_EQ(k["ground_truth_format"], "kitti");
  EXPECT_TRUE(k["static_cloud"]["accuracy"].is_null());  // no depth in a poses file
  const nlohmann::json t = run_json("eval --scene " + f.scene.string() + " --gt " + (f.dir / "tum.txt").string());
  expect_zero(t);
  EXPECT_EQ(t["ground_truth_format"], "tum");
}

TEST(EvalSceneCli, ModesAndBadGroundTruth) {
  // The ground truth is read before the scene, so any folder will do: no fixture needed.
  const fs::path dir = test::scratch_dir("eval_scene_cli_modes");
  const std::string scene = dir.string(), gt = (dir / "bad_poses.txt").string();
  std::ofstream(gt) << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0\n";
  std::string output;
  EXPECT_EQ(run("eval --gt " + gt + " 2>&1", &output), 2) << output;  // neither --pred nor --scene
  EXPECT_EQ(run("eval --scene " + scene + " --pred " + gt + " --gt " + gt + " 2>&1", &output), 2) << output;
  EXPECT_EQ(run("eval --scene " + scene + " --whole-clip --gt " + gt + " 2>&1", &output), 2) << output;
  EXPECT_EQ(run("eval --scene " + scene + " --pose-refine off --gt " + gt + " 2>&1", &output), 2) << output;
  ASSERT_EQ(run("eval --scene " + scene + " --gt " + gt + " 2>&1", &output), 1) << output;
  EXPECT_EQ(output, "lfg4d: error: " + gt + ": line 2: 7 numbers, a KITTI pose has 12 (row-major 3x4 camera-to-world)\n");
  ASSERT_EQ(run("eval --help", &output), 0);
  EXPECT_NE(output.find("trajectories.{prediction,zero_motion,constant_velocity}"), std::string::npos) << output;
  EXPECT_NE(output.find("columns.{all,observed,future,static_baseline_future}"), std::string::npos) << output;
}
