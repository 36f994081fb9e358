// Real depth, end to end: `lfg4d predict` with the bundled model on ../shared/clips/kitti-raw-lidar (39
// KITTI frames of a traffic jam under a bridge), then `lfg4d eval --lidar` against the frames' LiDAR
// (measuring only: never trained on). The bundled model scored AbsRel 0.331 / delta<1.25 0.433 with one
// scale for the clip when this test was written; the street-student issue's goal is 0.15 / 0.80. The
// bounds below catch a regression of the model or of the view mapping, not the goal. Skipped, saying
// so, when the clip is absent.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/common/test_support.h"

TEST(LidarDepthCli, TheBundledModelsDepthOnARealDriveAgainstLidar) {
  const auto clip = lfg::test::shared_dir() / "clips" / "kitti-raw-lidar";
  LFG_REQUIRE_FILE(clip / "depth_lidar" / "0000000000.png");
  const auto out = lfg::test::scratch_dir("lidar_depth_cli");
  const std::string lfg4d = lfg::test::lfg4d_binary().string();
  std::string log;
  ASSERT_EQ(lfg::test::run_command(lfg4d + " predict --input " + (clip / "image_02").string() + " --fps 10 --no-cache --out " +
                                       (out / "p.npz").string(),
                                   &log),
            0)
      << log;
  std::string json;
  ASSERT_EQ(lfg::test::run_command(lfg4d + " eval --pred " + (out / "p.npz").string() + " --lidar " +
                                       (clip / "depth_lidar").string() + " --json 2>/dev/null",
                                   &json),
            0)
      << json;
  const auto j = nlohmann::json::parse(json, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << json;
  const auto& s = j["one_scale_for_the_clip"];
  std::printf("[ kitti-raw-lidar ] %d frames, %lld returns: AbsRel %.3f, RMSE %.2f m, delta<1.25 %.3f (clip scale %.3f)\n",
              j["frames"].get<int>(), s["pixels"].get<long long>(), s["abs_rel"].get<double>(), s["rmse"].get<double>(),
              s["delta1"].get<double>(), j["clip_scale"].get<double>());
  EXPECT_EQ(j["frames"], 39);
  EXPECT_GT(s["pixels"].get<long long>(), 300000);
  EXPECT_LT(s["abs_rel"].get<double>(), 0.36);
  EXPECT_GT(s["delta1"].get<double>(), 0.40);
}
