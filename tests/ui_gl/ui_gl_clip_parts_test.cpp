// A long clip's parts folder (pipeline/clip_parts.h) in the viewer: it opens on the first part with the
// whole clip on the timeline, and moving the cursor into another part's time loads that part in place:
// the cursor, the camera and what was measured stay, and the frames of the part shown are the part's.
#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/clip_parts.h"
#include "recon/fusion/move_scene.h"
#include "recon/fusion/scene_io.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "tests/ui_gl/headless_viewer.h"

namespace lfg::ui {
namespace {
namespace fs = std::filesystem;

// Two parts of a clip: the two-window scene (frames 0..5 observed, 0..0.5 s), and the same drive 5
// frames on (frames 5..10, sharing frame 5), 10 world units further along x.
fs::path write_two_parts(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  pipeline::PartsIndex index;
  index.part_frames = 6;
  index.shared_frames = 1;
  for (int k = 0; k < 2; ++k) {
    Scene4D scene = test::make_two_window_scene();
    for (SceneCamera& c : scene.cameras) {
      c.time += 0.5 * k;
      c.frame_index += 5 * k;
      if (c.predicted_from >= 0) c.predicted_from += 5 * k;
    }
    for (DynamicFrame& f : scene.dynamic_frames) {
      f.time += 0.5 * k;
      f.frame_index += 5 * k;
    }
    Eigen::Matrix4f along = Eigen::Matrix4f::Identity();
    along(0, 3) = 10.0f * k;
    fusion::move_scene(scene, along);
    pipeline::ClipPart part{"part-00" + std::to_string(k), 5 * k, 6, {}, {}};
    for (int i = 0; i < 6; ++i) {
      part.times.push_back(0.5 * k + 0.1 * i);
      part.frame_index.push_back(5 * k + i);
    }
    fusion::save_scene(scene, dir / part.dir);
    index.parts.push_back(part);
  }
  pipeline::save_parts_index(index, dir);
  return dir;
}

TEST(UiGlClipParts, TheCursorInAnotherPartsTimeLoadsThatPartInPlace) {
  auto h = test::make_headless_viewer();
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  const fs::path dir = write_two_parts("ui_gl_clip_parts");
  EXPECT_EQ(classify_input(dir), InputKind::Parts);
  v.open(dir);
  ASSERT_TRUE(h->wait_for_load());
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_EQ(v.scene()->part, 0);
  // The axis spans both parts: part 1's frames wait on it, named by their part.
  const Timeline& axis = v.state().timeline.timeline();
  EXPECT_NEAR(axis.end(), 1.1, 1e-6) << "part 1's last observed frame (1.0 s) and one period (its predicted frames come with it)";
  int waiting = 0;
  for (const TimelineTick& k : axis.ticks())
    if (k.waiting) {
      EXPECT_EQ(k.part, 1);
      ++waiting;
    }
  EXPECT_EQ(waiting, 5) << "frames 6..10; frame 5 is part 0's too";

  v.state().camera_mode = CameraMode::Orbit;  // the user's own view, which a new part must not move
  for (int i = 0; i < 60; ++i) h->idle();    // two seconds: the glide into it is over
  const Eigen::Matrix4f view = v.last_camera().world_to_camera();
  MeasureEnd a, b;  // a measurement in the clip's world
  b.position = {3, 0, 5};
  v.state().measure.pick(v.scene()->scene, a);
  v.state().measure.pick(v.scene()->scene, b);
  ASSERT_EQ(v.state().measure.measurements().size(), 1u);
  v.state().timeline.seek(0.8);
  h->idle();  // the cursor left part 0: part 1 loads
  ASSERT_TRUE(h->wait_for_load());
  ASSERT_EQ(v.scene()->part, 1) << v.last_error();
  EXPECT_NEAR(v.state().timeline.time(), 0.8, 1e-9);
  EXPECT_LT((v.last_camera().world_to_camera() - view).norm(), 1e-5);
  EXPECT_EQ(v.state().measure.measurements().size(), 1u);
  // Part 1 is shown, in its place in the clip's world: its first frame, 5, is 10 units on.
  const SceneCamera& at = v.scene()->scene.cameras.front();
  EXPECT_EQ(at.frame_index, 5);
  EXPECT_NEAR(at.cam_to_world(0, 3), 10.0, 1e-5);
  for (const TimelineTick& k : v.state().timeline.timeline().ticks())
    if (k.waiting) EXPECT_EQ(k.part, 0);

  v.state().timeline.seek(0.2);
  h->idle();
  ASSERT_TRUE(h->wait_for_load());
  EXPECT_EQ(v.scene()->part, 0);
}

}  // namespace
}  // namespace lfg::ui
