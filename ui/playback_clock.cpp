#include "ui/playback_clock.h"

#include <algorithm>
#include <cmath>

namespace lfg::ui {

void PlaybackClock::seek(double t) { time_ = std::clamp(t, start_, std::max(start_, end_)); }

void PlaybackClock::set_range(double start, double end) {
  start_ = start;
  end_ = std::max(start, end);
  seek(time_);
}

void PlaybackClock::tick(double dt) {
  if (!playing_) return;
  const double length = end_ - start_;
  double t = time_ + dt * speed_;
  if (length <= 0) {
    time_ = start_;
    return;
  }
  if (t > end_ || t < start_) {
    if (loop_) {
      t = start_ + std::fmod(std::fmod(t - start_, length) + length, length);
    } else {
      t = std::clamp(t, start_, end_);
      playing_ = false;
    }
  }
  time_ = t;
}

}  // namespace lfg::ui
