// Timeline layout, latest-at lookups, stepping, scrubbing, looping and speed on a two-window scene.
#include <gtest/gtest.h>

#include "tests/ui/ui_synthetic_scene.h"
#include "ui/timeline_state.h"

namespace lfg::ui {
namespace {

Timeline two_windows() { return Timeline::from_scene(test::make_two_window_scene()); }

TEST(UiTimeline, TicksAreSortedObservedBeforePredicted) {
  const Timeline tl = two_windows();
  ASSERT_EQ(tl.ticks().size(), 10u);
  EXPECT_DOUBLE_EQ(tl.ticks()[3].time, 0.3);
  EXPECT_FALSE(tl.ticks()[3].is_future);
  EXPECT_TRUE(tl.ticks()[4].is_future);
  EXPECT_EQ(tl.ticks()[4].predicted_from, 2);
  EXPECT_NEAR(tl.period(), 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(tl.start(), 0.0);
  EXPECT_NEAR(tl.end(), 0.8, 1e-9);  // one period after the last frame
}

TEST(UiTimeline, WindowBoundariesSplitObservedFromPredicted) {
  const Timeline tl = two_windows();
  ASSERT_EQ(tl.windows().size(), 2u);
  const WindowSpan& w0 = tl.windows()[0];
  EXPECT_EQ(w0.window, 0);
  EXPECT_DOUBLE_EQ(w0.start, 0.0);
  EXPECT_DOUBLE_EQ(w0.observed_end, 0.2);
  EXPECT_DOUBLE_EQ(w0.end, 0.4);
  const WindowSpan& w1 = tl.windows()[1];
  EXPECT_DOUBLE_EQ(w1.start, 0.3);
  EXPECT_DOUBLE_EQ(w1.observed_end, 0.5);
  EXPECT_DOUBLE_EQ(w1.end, 0.7);
}

TEST(UiTimeline, LatestAtTheCursor) {
  const Timeline tl = two_windows();
  EXPECT_EQ(tl.latest_at(-0.01), -1);
  EXPECT_EQ(tl.latest_at(0.0), 0);
  EXPECT_EQ(tl.latest_at(0.19), 1);  // between frames: the latest one before the cursor
  // 0.3 has an observed frame and a prediction of it: the preference decides.
  EXPECT_EQ(tl.latest_at(0.35, FramePreference::Observed), 3);
  EXPECT_EQ(tl.latest_at(0.35, FramePreference::Predicted), 4);
  // After the last observed frame only predictions exist: shown with what they were predicted from.
  const int k = tl.latest_at(0.65);
  ASSERT_EQ(k, 8);
  EXPECT_TRUE(tl.ticks()[k].is_future);
  EXPECT_EQ(tl.ticks()[k].frame_index, 6);
  EXPECT_EQ(tl.ticks()[k].predicted_from, 5);
  EXPECT_EQ(tl.latest_at(5.0), 9);  // long after the end: still the last value
}

TEST(UiTimeline, StepsOverDistinctTimes) {
  const Timeline tl = two_windows();
  EXPECT_NEAR(tl.step_from(0.0, +1), 0.1, 1e-12);
  EXPECT_NEAR(tl.step_from(0.05, +1), 0.1, 1e-12);
  EXPECT_NEAR(tl.step_from(0.05, -1), 0.0, 1e-12);
  EXPECT_NEAR(tl.step_from(0.3, +1), 0.4, 1e-12);  // two frames at 0.3 are one step
  EXPECT_NEAR(tl.step_from(0.7, +1), 0.7, 1e-12);  // nothing after the last
  EXPECT_NEAR(tl.step_from(0.0, -1), 0.0, 1e-12);
}

// A clip of 10 frames at 10 Hz, decoded while the model runs (frames are not needed by the timeline).
Clip decoded_clip() {
  Clip clip;
  clip.fps = clip.hz = 10;
  for (int k = 0; k < 10; ++k) clip.add(cv::Mat(), k);
  return clip;
}

TEST(UiTimeline, DecodedFramesSpanTheClipBeforeAnyWindow) {
  const Clip clip = decoded_clip();
  const Timeline tl = Timeline::from_scene(Scene4D{}, &clip);
  ASSERT_EQ(tl.ticks().size(), 10u);
  for (const auto& k : tl.ticks()) {
    EXPECT_TRUE(k.waiting);
    EXPECT_FALSE(k.is_future);
  }
  EXPECT_DOUBLE_EQ(tl.start(), 0.0);
  EXPECT_NEAR(tl.end(), 1.0, 1e-9);
  EXPECT_TRUE(tl.windows().empty()) << "no window holds a decoded frame yet";
  EXPECT_EQ(tl.ticks()[tl.latest_at(0.55)].frame_index, 5);
}

TEST(UiTimeline, DecodedFramesFillInWhatTheWindowsSoFarLack) {
  const Clip clip = decoded_clip();
  const Timeline tl = Timeline::from_scene(test::make_two_window_scene(), &clip);
  // The scene observes frames 0..5 (and predicts 3, 4, 6, 7): frames 6..9 wait for the model.
  ASSERT_EQ(tl.ticks().size(), 14u);
  EXPECT_NEAR(tl.end(), 1.0, 1e-9) << "the axis spans the whole clip";
  ASSERT_EQ(tl.windows().size(), 2u);
  EXPECT_DOUBLE_EQ(tl.windows()[1].end, 0.7);
  EXPECT_FALSE(tl.ticks()[tl.latest_at(0.5)].waiting);
  // Frame 6 was predicted but not observed yet: the decoded frame is its observation (the same rule).
  const TimelineTick& observed = tl.ticks()[tl.latest_at(0.6, FramePreference::Observed)];
  EXPECT_TRUE(observed.waiting);
  EXPECT_EQ(observed.frame_index, 6);
  const TimelineTick& predicted = tl.ticks()[tl.latest_at(0.6, FramePreference::Predicted)];
  EXPECT_TRUE(predicted.is_future);
  EXPECT_EQ(predicted.frame_index, 6);
  EXPECT_TRUE(tl.ticks()[tl.latest_at(0.95)].waiting);
}

TEST(UiTimelineState, StepPausesAndWrapsOnlyWhenLooping) {
  TimelineState state(two_windows());
  state.clock().play();
  state.step(+1);
  EXPECT_FALSE(state.clock().playing());
  EXPECT_NEAR(state.time(), 0.1, 1e-12);
  state.seek(0.7);
  state.step(+1);
  EXPECT_NEAR(state.time(), 0.0, 1e-12);  // loop is on by default
  state.step(-1);
  EXPECT_NEAR(state.time(), 0.7, 1e-12);
  state.clock().set_loop(false);
  state.step(+1);
  EXPECT_NEAR(state.time(), 0.7, 1e-12);
}

TEST(UiTimelineState, AxisMapsPixelsToTimesAndBack) {
  const TimelineAxis axis{100, 900, 0.0, 0.8};
  EXPECT_DOUBLE_EQ(axis.time_at(100), 0.0);
  EXPECT_DOUBLE_EQ(axis.time_at(500), 0.4);
  EXPECT_DOUBLE_EQ(axis.time_at(-50), 0.0);   // clamped left of the bar
  EXPECT_DOUBLE_EQ(axis.time_at(1200), 0.8);  // and right of it
  EXPECT_FLOAT_EQ(axis.x_at(0.2), 300);
  EXPECT_FLOAT_EQ(axis.x_at(axis.time_at(640)), 640);
}

TEST(UiTimelineState, DragScrubsToTheNearestFrameAndResumes) {
  TimelineState state(two_windows());
  const TimelineAxis axis{100, 900, state.timeline().start(), state.timeline().end()};
  state.clock().play();
  state.press(axis, 430);  // t = 0.33 -> frame at 0.3
  EXPECT_TRUE(state.scrubbing());
  EXPECT_FALSE(state.clock().playing());
  EXPECT_NEAR(state.time(), 0.3, 1e-12);
  state.update(1.0);  // playback does not move the cursor while dragging
  EXPECT_NEAR(state.time(), 0.3, 1e-12);
  state.drag(axis, 880);  // t = 0.78 -> the last frame, 0.7
  EXPECT_NEAR(state.time(), 0.7, 1e-12);
  state.drag(axis, 5000);
  EXPECT_NEAR(state.time(), 0.7, 1e-12);
  state.drag(axis, 430, /*snap=*/false);
  EXPECT_NEAR(state.time(), 0.33, 1e-9);
  state.release();
  EXPECT_FALSE(state.scrubbing());
  EXPECT_TRUE(state.clock().playing());  // it was playing before the drag

  state.clock().pause();
  state.press(axis, 100);
  state.release();
  EXPECT_FALSE(state.clock().playing());  // and stays paused when it was paused
  state.drag(axis, 500);                  // a move without a press does nothing
  EXPECT_NEAR(state.time(), 0.0, 1e-12);
}

TEST(UiTimelineState, PlaybackLoopsOrStopsAtTheEnd) {
  TimelineState state(two_windows());
  state.seek(0.7);
  state.clock().play();
  state.update(0.15);  // 0.85 is past the end (0.8): wraps to 0.05
  EXPECT_NEAR(state.time(), 0.05, 1e-9);
  EXPECT_TRUE(state.clock().playing());
  state.clock().set_loop(false);
  state.seek(0.7);
  state.update(0.15);
  EXPECT_NEAR(state.time(), 0.8, 1e-9);
  EXPECT_FALSE(state.clock().playing());
  EXPECT_EQ(state.current_tick(), 9);  // the last frame stays on screen
}

TEST(UiTimelineState, SpeedPresetsScalePlayback) {
  TimelineState state(two_windows());
  state.clock().play();
  state.faster();
  EXPECT_DOUBLE_EQ(state.clock().speed(), 2);
  state.update(0.1);
  EXPECT_NEAR(state.time(), 0.2, 1e-9);
  for (int i = 0; i < 10; ++i) state.faster();
  EXPECT_DOUBLE_EQ(state.clock().speed(), 8);
  for (int i = 0; i < 20; ++i) state.slower();
  EXPECT_DOUBLE_EQ(state.clock().speed(), 0.125);
  state.seek(0);
  state.update(0.8);
  EXPECT_NEAR(state.time(), 0.1, 1e-9);
  // A speed set by hand between presets walks to the neighbouring presets.
  state.clock().set_speed(3);
  state.faster();
  EXPECT_DOUBLE_EQ(state.clock().speed(), 4);
  state.clock().set_speed(3);
  state.slower();
  EXPECT_DOUBLE_EQ(state.clock().speed(), 2);
}

TEST(UiTimelineState, EmptyTimelineIsHarmless) {
  TimelineState state;
  state.clock().play();
  state.update(1);
  state.step(+1);
  state.press(TimelineAxis{0, 100, 0, 0}, 50);
  state.release();
  EXPECT_DOUBLE_EQ(state.time(), 0);
  EXPECT_EQ(state.current_tick(), -1);
}

}  // namespace
}  // namespace lfg::ui
