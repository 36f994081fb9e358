// Shortcuts and the background job that keeps inference off the UI thread.
#include <gtest/gtest.h>

#include <algorithm>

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
  for (size_t i = 0; i < render::kPointColoringLabels.size(); ++i) press(Key::C, state);
  EXPECT_EQ(state.layers.color, render::PointColoring::Rgb);  // cycles round
  press(Key::C, state);
  EXPECT_EQ(state.layers.color, render::PointColoring::Semantic);
  press(Key::P, state);
  EXPECT_TRUE(state.layers.as_splats);
  press(Key::L, state);
  EXPECT_FALSE(state.timeline.clock().loop());
  press(Key::Equal, state);
  EXPECT_DOUBLE_EQ(state.timeline.clock().speed(), 2);
  press(Key::H, state);
  EXPECT_TRUE(state.show_help);
  press(Key::F12, state);
  EXPECT_TRUE(state.screenshot_requested);
  press(Key::M, state);
  EXPECT_TRUE(state.measure.active);
  press(Key::M, state);
  EXPECT_FALSE(state.measure.active);
  // Every key is bound once, and every action has a key.
  std::set<Key> keys;
  std::set<Action> actions;
  for (const auto& s : shortcuts()) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.label;
    actions.insert(s.action);
  }
  EXPECT_EQ(actions.size(), static_cast<size_t>(Action::Quit) + 1);
}

TEST(UiShortcuts, EscClosesTheHelpFirstThenQuitsAndCtrlQQuits) {
  ViewerState state = state_on_scene();
  press(Key::H, state);
  ASSERT_TRUE(state.show_help);
  press(Key::Escape, state);
  EXPECT_FALSE(state.show_help);
  EXPECT_FALSE(state.quit_requested);
  press(Key::Escape, state);
  EXPECT_TRUE(state.quit_requested);
  Action action;
  EXPECT_FALSE(action_for(Key::Q, &action)) << "Q alone is no shortcut: Ctrl+Q is";
  const auto& table = shortcuts();
  const auto ctrl_q = std::find_if(table.begin(), table.end(), [](const Shortcut& s) { return s.key == Key::Q; });
  ASSERT_NE(ctrl_q, table.end());
  EXPECT_TRUE(ctrl_q->ctrl);
  EXPECT_EQ(ctrl_q->action, Action::Quit);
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

// A clip's load: 5 % in 2 s of decoding, then the model's windows at 10 % every 4 s. From the start
// the ETA would be a guess from the decoding's speed; measured from the first window it is the windows'.
TEST(UiBackgroundJob, EtaComesFromTheWorkAfterMeasureFrom) {
  Progress p;
  const auto start = Progress::Clock::now();
  p.set(0.05);
  EXPECT_NEAR(p.eta_seconds(start + std::chrono::seconds(2)), 2 * 0.95 / 0.05, 0.5);  // 38 s: the guess
  p.measure_from(start + std::chrono::seconds(2));
  EXPECT_LT(p.eta_seconds(start + std::chrono::seconds(3)), 0);  // no window done yet: no estimate
  p.set(0.15);
  EXPECT_NEAR(p.eta_seconds(start + std::chrono::seconds(6)), 4 * 0.85 / 0.10, 1e-6);  // 34 s
}

}  // namespace
}  // namespace lfg::ui
