#pragma once
// When the next partial scene of a clip still being predicted is due (pipeline::Callbacks::on_partial):
// the first at once, then at most every `min_gap` seconds, or every 4 times the last one took when
// fusing takes longer, so streaming costs the prediction at most a fifth of its time.
#include <algorithm>
#include <chrono>

namespace lfg::pipeline {

class PartialPace {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PartialPace(double min_gap) : min_gap_(min_gap), gap_(min_gap) {}
  bool due(Clock::time_point now = Clock::now()) const {
    return first_ || std::chrono::duration<double>(now - last_).count() >= gap_;
  }
  // A partial scene was made, taking `seconds`, finishing at `now`.
  void took(double seconds, Clock::time_point now = Clock::now()) {
    first_ = false;
    last_ = now;
    gap_ = std::max(min_gap_, 4 * seconds);
  }

 private:
  double min_gap_, gap_;
  bool first_ = true;
  Clock::time_point last_;
};

}  // namespace lfg::pipeline
