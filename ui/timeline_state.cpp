#include "ui/timeline_state.h"

#include <algorithm>
#include <iterator>

namespace lfg::ui {

double TimelineAxis::time_at(float x) const {
  if (x1 <= x0) return t0;
  const double u = std::clamp((x - x0) / static_cast<double>(x1 - x0), 0.0, 1.0);
  return t0 + u * (t1 - t0);
}

float TimelineAxis::x_at(double t) const {
  if (t1 <= t0) return x0;
  const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return static_cast<float>(x0 + u * (x1 - x0));
}

TimelineState::TimelineState(Timeline timeline) { set_timeline(std::move(timeline)); }

void TimelineState::set_timeline(Timeline timeline) {
  timeline_ = std::move(timeline);
  clock_.set_range(timeline_.start(), timeline_.end());
}

void TimelineState::update(double dt) {
  if (!scrubbing_) clock_.tick(dt);
}

void TimelineState::step(int direction) {
  clock_.pause();
  const double now = clock_.time();
  double next = timeline_.step_from(now, direction);
  if (next == now && clock_.loop() && !timeline_.empty()) {
    const auto& ticks = timeline_.ticks();
    next = direction > 0 ? ticks.front().time : ticks.back().time;
  }
  clock_.seek(next);
}

void TimelineState::faster() {
  const double* next = std::upper_bound(std::begin(kSpeeds), std::end(kSpeeds), clock_.speed());
  if (next != std::end(kSpeeds)) clock_.set_speed(*next);
}

void TimelineState::slower() {
  const double* below = std::lower_bound(std::begin(kSpeeds), std::end(kSpeeds), clock_.speed());
  if (below != std::begin(kSpeeds)) clock_.set_speed(*(below - 1));
}

void TimelineState::press(const TimelineAxis& axis, float x, bool snap) {
  if (!scrubbing_) resume_after_scrub_ = clock_.playing();
  scrubbing_ = true;
  clock_.pause();
  drag(axis, x, snap);
}

void TimelineState::drag(const TimelineAxis& axis, float x, bool snap) {
  if (!scrubbing_) return;
  const double t = axis.time_at(x);
  clock_.seek(snap ? timeline_.nearest_time(t) : t);
}

void TimelineState::release() {
  if (!scrubbing_) return;
  scrubbing_ = false;
  if (resume_after_scrub_) clock_.play();
}

}  // namespace lfg::ui
