// Shortcuts, picking under the mouse and the background job that keeps inference off the UI thread.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>

#include "tests/ui/ui_synthetic_scene.h"
#include "ui/background_job.h"
#include "ui/viewer_state.h"

namespace lfg::ui {
namespace {

ViewerState state_on_scene() {
  ViewerState state;
  state.timeline.set_timeline(Timeline::from_scene(test::make_two_window_scene()));
  return state;
}

bool press(Key key, ViewerState& state) {
  Action action;
  if (!action_for(key, &action)) return false;
  apply(action, state);
  return true;
}

TEST(UiShortcuts, SpaceArrowsAndFollow) {
  ViewerState state = state_on_scene();
  ASSERT_TRUE(press(Key::Space, state));
  EXPECT_TRUE(state.timeline.clock().playing());
  press(Key::Space, state);
  EXPECT_FALSE(state.timeline.clock().playing());
  press(Key::Right, state);
  press(Key::Right, state);
  EXPECT_NEAR(state.timeline.time(), 0.2, 1e-12);
  press(Key::Left, state);
  EXPECT_NEAR(state.timeline.time(), 0.1, 1e-12);

  state.camera_mode = CameraMode::Fly;
  press(Key::F, state);
  EXPECT_EQ(state.camera_mode, CameraMode::FollowEgo);
  press(Key::F, state);
  EXPECT_EQ(state.camera_mode, CameraMode::Fly);  // back to where it was
}

TEST(UiShortcuts, OtherKeysAndTheTable) {
  ViewerState state = state_on_scene();
  for (size_t i = 0; i < kColorModeNames.size(); ++i) press(Key::C, state);
  EXPECT_EQ(state.layers.color, ColorMode::Rgb);  // cycles round
  press(Key::C, state);
  EXPECT_EQ(state.layers.color, ColorMode::Semantic);
  press(Key::P, state);
  EXPECT_TRUE(state.layers.as_splats);
  press(Key::L, state);
  EXPECT_FALSE(state.timeline.clock().loop());
  press(Key::Equal, state);
  EXPECT_DOUBLE_EQ(state.timeline.clock().speed(), 2);
  press(Key::H, state);
  EXPECT_TRUE(state.show_help);
  press(Key::S, state);
  EXPECT_TRUE(state.screenshot_requested);
  // Every key is bound once, and every action has a key.
  std::set<Key> keys;
  std::set<Action> actions;
  for (const auto& s : shortcuts()) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.label;
    actions.insert(s.action);
  }
  EXPECT_EQ(actions.size(), static_cast<size_t>(Action::ToggleHelp) + 1);
}

TEST(UiSelection, PicksTheMarkerUnderTheMouse) {
  // A plain perspective looking down -z (OpenGL convention): x_ndc = x / -z, y_ndc = y / -z.
  Eigen::Matrix4f proj = Eigen::Matrix4f::Zero();
  proj(0, 0) = 1;
  proj(1, 1) = 1;
  proj(2, 2) = -1.0f;
  proj(2, 3) = -0.2f;  // near 0.1, far infinity
  proj(3, 2) = -1;
  const Viewport vp{200, 100};
  const std::vector<Eigen::Vector3f> centres = {{0, 0, -2}, {1, 0, -2}, {0, 0, 2}, {1.02f, 0, -4}};
  Eigen::Vector2f px;
  ASSERT_TRUE(project_to_pixel(proj, vp, centres[1], &px));
  EXPECT_NEAR(px.x(), 150, 1e-4);  // x_ndc = 0.5
  EXPECT_NEAR(px.y(), 50, 1e-4);
  EXPECT_FALSE(project_to_pixel(proj, vp, centres[2], &px));  // behind the camera

  EXPECT_EQ(pick_nearest(centres, proj, vp, {101, 50}, 5), 0);
  EXPECT_EQ(pick_nearest(centres, proj, vp, {150, 52}, 5), 1);
  EXPECT_EQ(pick_nearest(centres, proj, vp, {127, 50}, 5), 3);  // x_ndc 0.255 -> pixel 125.5
  EXPECT_EQ(pick_nearest(centres, proj, vp, {170, 80}, 5), -1);
}

TEST(UiBackgroundJob, RunsOffTheCallingThreadAndReportsProgress) {
  BackgroundJob<int> job;
  const auto caller = std::this_thread::get_id();
  std::atomic<bool> go{false};
  job.start(
      [&](Progress& p) {
        EXPECT_NE(std::this_thread::get_id(), caller);
        p.set(0.5, "half");
        while (!go) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return 42;
      },
      "answer");
  while (job.progress()->fraction() < 0.5) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(job.running());  // the caller is free while the task waits
  EXPECT_FALSE(job.take().has_value());
  EXPECT_EQ(job.progress()->stage(), "half");
  go = true;
  while (!job.done()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::exception_ptr error;
  auto result = job.take(&error);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(*result, 42);
  EXPECT_FALSE(error);
  EXPECT_FALSE(job.running());
}

TEST(UiBackgroundJob, CancelStopsTheTaskWithAnError) {
  BackgroundJob<int> job;
  job.start(
      [](Progress& p) -> int {
        while (!p.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        throw Cancelled();
      },
      "forever");
  job.cancel();
  while (!job.done()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::exception_ptr error;
  EXPECT_FALSE(job.take(&error).has_value());
  ASSERT_TRUE(error);
  EXPECT_THROW(std::rethrow_exception(error), Cancelled);
}

TEST(UiBackgroundJob, EtaExtrapolatesTheTimeSoFar) {
  Progress p;
  const auto start = Progress::Clock::now();
  EXPECT_LT(p.eta_seconds(), 0);
  p.set(0.25);
  const double elapsed = p.elapsed_seconds(start + std::chrono::seconds(10));
  EXPECT_NEAR(p.eta_seconds(start + std::chrono::seconds(10)), elapsed * 3, 1e-6);
  EXPECT_NEAR(elapsed, 10, 0.1);
  p.set(2.0);
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
}

}  // namespace
}  // namespace lfg::ui
