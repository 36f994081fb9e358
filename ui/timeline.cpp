#include "ui/timeline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace lfg::ui {

Timeline::Timeline(std::vector<TimelineTick> ticks) : ticks_(std::move(ticks)) {
  std::stable_sort(ticks_.begin(), ticks_.end(), [](const TimelineTick& a, const TimelineTick& b) {
    if (std::abs(a.time - b.time) > kTimeEpsilon) return a.time < b.time;
    return !a.is_future && b.is_future;
  });
  for (const auto& tick : ticks_) {
    tick_times_.push_back(tick.time);
    tick_future_.push_back(tick.is_future);
  }
  for (const auto& tick : ticks_)
    if (times_.empty() || tick.time - times_.back() > kTimeEpsilon) times_.push_back(tick.time);
  period_ = median_spacing(times_);

  std::map<int, WindowSpan> spans;
  for (const auto& tick : ticks_) {
    if (tick.waiting) continue;
    auto [it, fresh] = spans.try_emplace(tick.window, WindowSpan{tick.window, tick.time, tick.time, tick.time});
    WindowSpan& span = it->second;
    span.start = std::min(span.start, tick.time);
    span.end = std::max(span.end, tick.time);
    if (!tick.is_future) span.observed_end = fresh ? tick.time : std::max(span.observed_end, tick.time);
  }
  for (auto& [window, span] : spans) windows_.push_back(span);
}

Timeline Timeline::from_scene(const Scene4D& scene, const Clip* decoded, const std::vector<TimelineTick>& elsewhere) {
  std::vector<TimelineTick> ticks;
  if (!scene.cameras.empty()) {
    for (const auto& cam : scene.cameras)
      ticks.push_back({cam.time, cam.frame_index, cam.is_future, cam.predicted_from, cam.window});
  } else {
    for (const auto& frame : scene.dynamic_frames)
      ticks.push_back({frame.time, frame.frame_index, frame.is_future, frame.predicted_from, 0});
  }
  std::set<int> observed;
  for (const auto& tick : ticks)
    if (!tick.is_future) observed.insert(tick.frame_index);
  if (decoded)
    for (size_t i = 0; i < decoded->size(); ++i)
      if (!observed.count(decoded->frame_index[i]))
        ticks.push_back({decoded->time[i], decoded->frame_index[i], false, -1, -1, true});
  for (const TimelineTick& tick : elsewhere)
    if (tick.waiting && !observed.count(tick.frame_index)) ticks.push_back(tick);
  return Timeline(std::move(ticks));
}

int Timeline::latest_at(double t, FramePreference prefer) const {
  return latest_index(tick_times_, tick_future_, t, prefer);
}

double Timeline::step_from(double t, int direction) const {
  if (direction > 0) {
    auto it = std::upper_bound(times_.begin(), times_.end(), t + kTimeEpsilon);
    return it == times_.end() ? t : *it;
  }
  auto it = std::lower_bound(times_.begin(), times_.end(), t - kTimeEpsilon);
  return it == times_.begin() ? t : *(it - 1);
}

double Timeline::nearest_time(double t) const {
  if (times_.empty()) return t;
  auto it = std::lower_bound(times_.begin(), times_.end(), t);
  if (it == times_.end()) return times_.back();
  if (it == times_.begin()) return *it;
  return (t - *(it - 1) <= *it - t) ? *(it - 1) : *it;
}

}  // namespace lfg::ui
