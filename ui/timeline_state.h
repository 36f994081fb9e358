#pragma once
// Everything the timeline widget does, without the widget: the playback clock over a Timeline,
// stepping frame by frame, speed presets, and scrubbing by dragging along a bar of pixels.
// The ImGui panel only forwards mouse positions and button presses here and draws the result.
#include "ui/playback_clock.h"
#include "ui/timeline.h"

namespace lfg::ui {

// Maps the timeline bar's pixels [x0, x1] to clip times [t0, t1] and back (clamped to the bar).
struct TimelineAxis {
  float x0 = 0, x1 = 1;
  double t0 = 0, t1 = 1;
  double time_at(float x) const;
  float x_at(double t) const;
};

class TimelineState {
 public:
  TimelineState() = default;
  explicit TimelineState(Timeline timeline);
  void set_timeline(Timeline timeline);  // keeps the cursor where it is when it still fits

  const Timeline& timeline() const { return timeline_; }
  PlaybackClock& clock() { return clock_; }
  const PlaybackClock& clock() const { return clock_; }
  double time() const { return clock_.time(); }
  // The tick shown at the cursor (latest at or before it), -1 before the first.
  int current_tick() const { return timeline_.latest_at(clock_.time(), preference_); }

  void set_preference(FramePreference p) { preference_ = p; }
  FramePreference preference() const { return preference_; }

  // Wall-clock time since the last UI frame; advances the cursor when playing and not scrubbing.
  void update(double dt);
  // Moves the cursor to the next (+1) or previous (-1) frame and pauses; wraps round when looping.
  void step(int direction);
  void seek(double t) { clock_.seek(t); }

  // Speed presets (clip seconds per wall-clock second), 1/8 to 8; faster() and slower() walk them.
  static constexpr double kSpeeds[] = {0.125, 0.25, 0.5, 1, 2, 4, 8};
  void faster();
  void slower();

  // Scrubbing: press on the bar starts a drag (pausing playback), every drag moves the cursor to the
  // frame nearest the pointer (or the exact time with snap off), release ends it and resumes playback
  // when it was playing before.
  void press(const TimelineAxis& axis, float x, bool snap = true);
  void drag(const TimelineAxis& axis, float x, bool snap = true);
  void release();
  bool scrubbing() const { return scrubbing_; }

 private:
  Timeline timeline_;
  PlaybackClock clock_;
  FramePreference preference_ = FramePreference::Observed;
  bool scrubbing_ = false, resume_after_scrub_ = false;
};

}  // namespace lfg::ui
