#include "ui/background_job.h"

#include <algorithm>

namespace lfg::ui {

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
  if (f <= 0) return -1;
  return elapsed_seconds(now) * (1 - f) / f;
}

}  // namespace lfg::ui
