#include "recon/train/schedule.h"

#include <algorithm>
#include <cmath>

namespace lfg::train {

double learning_rate(const OptimConfig& o, int step, int total_steps) {
  if (step < o.warmup_steps) {
    const double t = static_cast<double>(step) / o.warmup_steps;
    return o.lr * (o.warmup_start + (1.0 - o.warmup_start) * t);
  }
  const int decay_steps = std::max(1, total_steps - o.warmup_steps - 1);
  const double t = std::min(1.0, static_cast<double>(step - o.warmup_steps) / decay_steps);
  return o.lr * (o.final_lr + (1.0 - o.final_lr) * 0.5 * (1.0 + std::cos(M_PI * t)));
}

}  // namespace lfg::train
