#pragma once
// The frames of a scene laid out on a time axis: one tick per frame (observed or predicted), the spans
// of the model's windows, and "latest value at the cursor" lookups (Rerun's model). Plain C++, no ImGui.
#include <vector>

#include "recon/clip.h"
#include "recon/scene.h"
#include "recon/scene_at_time.h"  // kTimeEpsilon, FramePreference, latest_index

namespace lfg::ui {

struct TimelineTick {
  double time = 0;
  int frame_index = 0;
  bool is_future = false;
  int predicted_from = -1;  // future frames: the last observed frame of their window
  int window = 0;
  // A frame the scene shown does not hold: a decoded frame of a clip still being predicted that no
  // window holds yet, or (part >= 0) a frame of another part of a long clip (pipeline/clip_parts.h),
  // loaded when the cursor reaches it.
  bool waiting = false;
  int part = -1;
};

// One model window on the axis: observed frames in [start, observed_end], predicted ones after it.
struct WindowSpan {
  int window = 0;
  double start = 0, observed_end = 0, end = 0;
};

class Timeline {
 public:
  Timeline() = default;
  explicit Timeline(std::vector<TimelineTick> ticks);
  // Ticks from the scene's cameras (its trajectory); from its dynamic frames when it has no cameras.
  // While a clip is predicted, DECODED (when set) adds a waiting tick for each decoded frame that no
  // observed camera of the scene holds yet, so the axis spans the whole clip from the start; ELSEWHERE
  // adds the waiting ticks of a long clip's other parts, less the frames the scene holds.
  static Timeline from_scene(const Scene4D& scene, const Clip* decoded = nullptr,
                             const std::vector<TimelineTick>& elsewhere = {});

  const std::vector<TimelineTick>& ticks() const { return ticks_; }  // sorted by (time, is_future)
  const std::vector<WindowSpan>& windows() const { return windows_; }  // waiting ticks belong to none
  bool empty() const { return ticks_.empty(); }
  // The axis runs from the first tick to one frame period after the last, so the last frame is
  // on screen for as long as the others when playing.
  double start() const { return ticks_.empty() ? 0 : ticks_.front().time; }
  double end() const { return ticks_.empty() ? 0 : ticks_.back().time + period_; }
  double period() const { return period_; }  // median spacing of distinct tick times

  // Index of the latest tick at or before T (ties between observed and predicted frames broken by
  // PREFER); -1 before the first tick.
  int latest_at(double t, FramePreference prefer = FramePreference::Observed) const;
  // The next distinct tick time after T (direction +1) or the previous one before T (-1); T itself
  // when there is none in that direction.
  double step_from(double t, int direction) const;
  // The tick time closest to T (T when the timeline is empty).
  double nearest_time(double t) const;

 private:
  std::vector<TimelineTick> ticks_;
  std::vector<double> tick_times_;
  std::vector<bool> tick_future_;
  std::vector<double> times_;  // distinct tick times, increasing
  std::vector<WindowSpan> windows_;
  double period_ = 0;
};

}  // namespace lfg::ui
