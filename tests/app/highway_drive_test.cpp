// The real highway clip end to end (`lfg4d run` with the bundled model and the default fusion): 89
// frames at 10 Hz of a car at a steady speed on a nearly straight road, no ground truth. What can be
// asserted without one is what a drive at one height and one speed implies: every window's scale comes
// from the road and stays level along the clip (chained on the overlap instead, the bundled model's
// window scales shrink to 0.45 of the first window's by the end), the camera moves forward and never back
// along the drive, and the drive stays nearly straight. Skipped, saying so, when the clip is absent.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recon/file_read.h"
#include "recon/fusion/scene_io.h"
#include "tests/common/drive_steps.h"
#include "tests/common/test_support.h"

using namespace lfg;

TEST(HighwayDrive, TheRoadScalesEveryWindowTheDriveGoesStraightOnAndFewThingsMove) {
  const auto clip = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(clip);
  const auto out = test::scratch_dir("highway_drive");
  std::string log;
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " run " + clip.string() + " --no-export --out " +
                                  (out / "run").string(),
                              &log),
            0)
      << log;
  EXPECT_TRUE(test::no_library_lines(log));  // issue 32: Ceres's glog lines, 2-13 per real clip
  const Scene4D scene = fusion::load_scene(out / "run");
  const auto report = nlohmann::json::parse(read_text_file(out / "run" / "fusion_report.json"));
  const int windows = static_cast<int>(scene.windows.size());
  ASSERT_GT(windows, 40);
  EXPECT_EQ(report["chain_scale"]["from"], "ground");
  EXPECT_GE(report["chain_scale"]["ground_scaled_windows"].get<int>(), windows - 3);  // all but a few have a road plane

  const double first = scene.windows.front().scale, last = scene.windows.back().scale;
  std::printf("[ highway ] %d windows, last window's scale %.3f of the first's, %d scaled from the road\n", windows,
              last / first, report["chain_scale"]["ground_scaled_windows"].get<int>());
  EXPECT_GT(last / first, 0.8);
  EXPECT_LT(last / first, 1.25);

  const test::DriveSteps d = test::drive_steps(scene);
  std::printf("[ highway ] %d of %d steps forward, %d back along the drive, path %.3fx the distance, last camera turned "
              "%.1f deg from the first\n",
              d.forward, d.steps, d.backward_along_drive, d.path_ratio, d.end_rotation_deg);
  EXPECT_GE(d.forward, 0.9 * d.steps);
  // Issue 31: the camera path (the observed cameras) of a car driving straight on at a steady speed goes
  // back nowhere and is nearly straight: measured 0 and 1.002 (the 128 backward steps and 20x of the issue
  // were of all the scene's cameras, the predicted ones among them).
  EXPECT_EQ(d.backward_along_drive, 0);
  EXPECT_LT(d.path_ratio, 1.05);
  // The road bends a little. The bundled model (stage lfg-small-camvid-2) measures 3.8-4.7 degrees (runs
  // differ in LibTorch's threaded rounding, and the drive's turn amplifies it), 98.7 without the heading
  // prior; the synthetic-only model bundled before it measured 5.8 (24.0 held to its untilted depth,
  // `--depth-tilt 0`). docs/fusion-and-outputs.md, pose refinement.
  EXPECT_LT(d.end_rotation_deg, 10.0);

  // The real-data issue's goal: fewer than 10 spurious moving objects. The bundled model finds none (the
  // synthetic-only model before it, 137: its motion head marked a band along the horizon in every window).
  // It misses the cars truly passing too, which this cannot see.
  std::printf("[ highway ] %zu moving objects\n", scene.instances.size());
  EXPECT_LT(scene.instances.size(), 10u);
}
