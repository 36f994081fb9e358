// The real-drive benchmark of the ego-motion issue, end to end: `lfg4d run` with the bundled model and
// the default pose refinement on ../shared/clips/kitti-seq1 (51 real KITTI frames at 10 Hz, about 60 m
// nearly straight, calib.txt beside the frames), then `lfg4d eval --scene` against the KITTI poses.
// Goals: whole-clip ATE at most 1.5 % of the path (the ego-motion issue asked 2 %), heading change within 2 degrees of the truth's, path
// length within 3 %. Skipped, saying so, when the clip is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "recon/fusion/scene_io.h"
#include "tests/common/drive_steps.h"
#include "tests/common/test_support.h"

using namespace lfg;

TEST(KittiDrive, TheFusedTrajectoryFollowsTheRealDrive) {
  const auto clip = test::shared_dir() / "clips" / "kitti-seq1";
  LFG_REQUIRE_FILE(clip / "poses.txt");
  const auto out = test::scratch_dir("kitti_drive");
  const std::string lfg4d = test::lfg4d_binary().string();
  std::string log;
  ASSERT_EQ(test::run_command(lfg4d + " run " + (clip / "image_l").string() + " --fps 10 --hz 10 --no-export --out " +
                                  (out / "run").string(),
                              &log),
            0)
      << log;
  EXPECT_TRUE(test::no_library_lines(log));  // issue 32: Ceres's glog lines on real clips
  std::string json;
  ASSERT_EQ(test::run_command(lfg4d + " eval --scene " + (out / "run").string() + " --gt " + (clip / "poses.txt").string() +
                                  " --json 2>/dev/null",
                              &json),
            0)
      << json;
  const auto j = nlohmann::json::parse(json, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << json;
  ASSERT_EQ(j["frames"], 51);
  const auto& p = j["trajectories"]["prediction"];
  const auto& truth = j["trajectories"]["ground_truth"];
  const double path = truth["path_length"].get<double>(), ate = p["ate"].get<double>();
  std::printf("[ kitti-seq1 ] ATE %.3f m over %.1f m (%.2f %%), path ratio %.3f, first-to-last rotation %.2f deg (truth %.2f)\n",
              ate, path, 100 * ate / path, p["path_ratio"].get<double>(), p["end_rotation_deg"].get<double>(),
              truth["end_rotation_deg"].get<double>());
  // The bundled model (stage lfg-small-camvid-2, trained on CamVid's labels too) measures 0.59 m (0.98 %)
  // with each window's travel read off the road, 0.69 m (1.15 %) with the poses' own (--travel poses).
  // The synthetic-only model bundled before it measured 0.43 m (0.7 %) with each frame's depth tilt, 1.00 m
  // held to its depth; docs/training.md says why the real labels' model is bundled all the same.
  EXPECT_LT(ate, 0.015 * path);
  // The road's scale keeps the drive's length (1.015; chained with the overlap fit's scale, 1.044).
  EXPECT_NEAR(p["path_ratio"].get<double>(), 1.0, 0.03);
  EXPECT_NEAR(p["end_rotation_deg"].get<double>(), truth["end_rotation_deg"].get<double>(), 2.0);
  EXPECT_NEAR(p["heading_net_deg"].get<double>(), truth["heading_net_deg"].get<double>(), 2.0);
  // In metres, without the alignment's scale (issue 31's goals: the path within 5 % of the truth's, the
  // ATE at most 3 % of it): the scene's metres come from calib.txt's camera height and each window's
  // travel from the road's flow (`--travel road`). Measured 0.977 and 0.68 m (1.14 %); 0.649 and
  // 10.8 % with the poses' own travel.
  std::printf("[ kitti-seq1 ] in metres: path ratio %.3f, ATE %.3f m (%.2f %%)\n", p["path_ratio_unscaled"].get<double>(),
              p["ate_unscaled"].get<double>(), 100 * p["ate_unscaled"].get<double>() / path);
  EXPECT_NEAR(p["path_ratio_unscaled"].get<double>(), 1.0, 0.05);
  EXPECT_LT(p["ate_unscaled"].get<double>(), 0.03 * path);

  // Forward: the camera moves along its own viewing axis on (nearly) every step.
  const test::DriveSteps d = test::drive_steps(fusion::load_scene(out / "run"));
  EXPECT_EQ(d.steps, 50);
  EXPECT_GE(d.forward, 0.9 * d.steps);
  EXPECT_EQ(d.backward_along_drive, 0);  // the camera path never goes back (issue 31; measured 0 of 50)
}
