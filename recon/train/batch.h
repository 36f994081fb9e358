#pragma once
// INTERNAL (includes torch): training samples stacked into the tensors the network and the losses take.
#include <torch/types.h>

#include <vector>

#include "recon/train/losses.h"
#include "recon/train/samples.h"

namespace lfg::train {

struct Batch {
  torch::Tensor images;  // [B,N,3,H,W] RGB in [0,1], the student's frames
  TeacherTargets targets;
  int observed = 0;
};

// All samples must have the same frame counts and size, and the same kind (geometry teachers or
// not, partial labels or not, photometric or not: the trainer draws a step's batch from one source).
// Semantic (motion) targets are set only when every frame of every sample has them, with or without
// geometry targets (real video windows carry the street teacher's classes).
Batch make_batch(const std::vector<TrainSample>& samples);
// The batch's tensors on `device` (the same tensors on the CPU).
Batch to_device(Batch batch, const torch::Device& device);

}  // namespace lfg::train
