// Geometric motion on the real highway clip end to end (`lfg4d run --motion geometric`, the bundled
// model and the default semantics, the street teacher's): the cars passing in the left lanes move,
// the rest of the frames does not. Skipped, saying so, when the clip is absent. The goals
// (issue 30): at least half of the vehicle pixels moving, at most 5 % of the others, fewer than 3
// spurious moving objects; the first two hold, the third does not yet: the passing cars come apart
// into short tracks (25 instances on 2026-12-25, about half of them fragments or spurious), so the
// count is printed, not asserted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recon/file_read.h"
#include "recon/fusion/scene_io.h"
#include "recon/instance_track.h"
#include "tests/common/test_support.h"

using namespace lfg;

TEST(HighwayMotion, ThePassingCarsMoveAndTheRoadDoesNot) {
  const auto clip = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(clip);
  const auto out = test::scratch_dir("highway_motion");
  std::string log;
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " run " + clip.string() + " --motion geometric --no-export --out " +
                                  (out / "run").string(),
                              &log),
            0)
      << log;
  EXPECT_TRUE(test::no_library_lines(log));
  const Scene4D scene = fusion::load_scene(out / "run");
  const auto report = nlohmann::json::parse(read_text_file(out / "run" / "fusion_report.json"));
  EXPECT_EQ(report["motion_source"], "geometric");
  const double vehicles = report["motion"]["vehicle_pixels_moving"].get<double>();
  const double others = report["motion"]["other_pixels_moving"].get<double>();
  int moving_tracks = 0;
  for (const auto& t : report["motion"]["tracks"]) moving_tracks += t["moving"].get<bool>();
  std::printf("[ highway motion ] %.3f of the vehicle pixels moving, %.4f of the others; %d of %zu tracks moving, "
              "%zu moving objects\n", vehicles, others, moving_tracks, report["motion"]["tracks"].size(),
              scene.instances.size());
  EXPECT_GE(vehicles, 0.5);
  EXPECT_LE(others, 0.05);
  EXPECT_GT(scene.instances.size(), 0u);
  // The tracker's continuation and the geometric parts rule took the count from 67 to 25 (54 with the
  // continuation alone): more than 40 means one of them stopped working.
  EXPECT_LE(scene.instances.size(), 40u);
  // No object jumps across the scene (the scene is in metres, from the assumed 1.5 m camera): every one
  // under 100 m/s. A sliver too small to fit once sent objects to the world's origin and back, 15 of them
  // at 120 to 1,900 m/s (recon/fusion/object_tracker.cpp); now the fastest is a two-pose fragment at
  // 59 m/s (a step of 4.7 m in 0.08 s: the model's depth of a partly seen car), the median 21 m/s.
  double fastest = 0;
  for (const DynamicInstance& object : scene.instances) fastest = std::max(fastest, instance_track(object).speed);
  std::printf("[ highway motion ] fastest moving object %.1f m/s\n", fastest);
  ASSERT_TRUE(scene.metric());
  EXPECT_LT(fastest, 100.0);
}
