#pragma once
// The learning-rate schedule of the paper (Sec. 4.1): linear warm-up from warmup_start * lr to lr
// over warmup_steps, then cosine annealing to final_lr * lr at the last step.
#include "recon/train/train_config.h"

namespace lfg::train {

double learning_rate(const OptimConfig& optim, int step, int total_steps);

}  // namespace lfg::train
