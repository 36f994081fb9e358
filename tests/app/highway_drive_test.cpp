// The real highway clip end to end (`lfg4d run` with the bundled model and the default fusion): 89
// frames at 10 Hz of a car at a steady speed on a nearly straight road, no ground truth. What can be
// asserted without one is what a drive at one height and one speed implies: every window's scale comes
// from the road and stays level along the clip (chained on the overlap instead, the bundled model's
// window scales shrink to 0.45 of the first window's by the end), the camera moves forward and never back
// along the drive, and the drive stays nearly straight. Skipped, saying so, when the clip is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "recon/file_read.h"
#include "recon/fusion/scene_io.h"
#include "recon/instance_track.h"
#include "recon/semantics.h"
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

  // The real-data issue's goal: fewer than 10 spurious moving objects. With the default `--motion both`
  // (issue 30) the geometric check finds the passing cars, so the count holds real ones too: 25 objects on
  // 2026-12-25 (the head alone finds none, and missed the passing cars). Every car on this road drives
  // along it, so an object whose track leaves the drive's direction by more than 30 degrees is spurious,
  // and so is a "person" (none walks on this highway): measured 6 (the right verge's posts, and short
  // tracks across the lanes).
  const SceneCamera* first_camera = nullptr;
  const SceneCamera* last_camera = nullptr;
  for (const SceneCamera& c : scene.cameras) {
    if (c.is_future) continue;
    if (!first_camera) first_camera = &c;
    last_camera = &c;
  }
  ASSERT_TRUE(first_camera && last_camera);
  const Eigen::Vector3f drive =
      (last_camera->cam_to_world.topRightCorner<3, 1>() - first_camera->cam_to_world.topRightCorner<3, 1>()).normalized();
  int spurious = 0;
  for (const DynamicInstance& object : scene.instances) {
    const InstanceTrack t = instance_track(object);
    const Eigen::Vector3f moved = t.path.back() - t.path.front();
    const bool along = moved.norm() > 0 && moved.normalized().dot(drive) > std::cos(30.0 * M_PI / 180.0);
    spurious += object.label == static_cast<uint8_t>(SemanticClass::Person) || !along;
  }
  std::printf("[ highway ] %zu moving objects, %d of them spurious (across the drive, or people)\n",
              scene.instances.size(), spurious);
  EXPECT_GT(scene.instances.size(), 0u);
  EXPECT_LT(spurious, 10);
}
