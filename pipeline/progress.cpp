#include "pipeline/progress.h"

#include <algorithm>

namespace lfg::pipeline {

void Progress::set(double fraction, const std::string& stage) {
  fraction_ = std::clamp(fraction, 0.0, 1.0);
  if (!stage.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = stage;
  }
}

std::string Progress::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

double Progress::elapsed_seconds(Clock::time_point now) const {
  return std::chrono::duration<double>(now - started_).count();
}

double Progress::eta_seconds(Clock::time_point now) const {
  const double f = fraction();
  std::lock_guard<std::mutex> lock(mutex_);
  const double done = f - measured_from_;
  if (!(done > 0)) return -1;
  return std::chrono::duration<double>(now - measured_since_).count() * (1 - f) / done;
}

void Progress::measure_from(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  measured_since_ = now;
  measured_from_ = fraction();
}

}  // namespace lfg::pipeline
