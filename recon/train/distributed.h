#pragma once
// INTERNAL (includes torch): the trainer's process group on PyTorch's c10d. Rank 0 serves a c10d
// TCPStore at MASTER_ADDR:MASTER_PORT (listening on that address only: listen_address.h), every rank joins a ProcessGroupGloo (CPU) or, on CUDA in a
// build that has it, a ProcessGroupNCCL. What the trainer needs of it: identical starting weights,
// gradients averaged over the ranks every step (so W ranks with b samples each take the step one
// process takes with W·b samples: every loss is a mean over clips), and the mean of the loss values.
#include <torch/nn/module.h>
#include <torch/types.h>

#include <memory>
#include <vector>

#include "recon/train/distributed_env.h"
#include "recon/train/trainer.h"

namespace lfg::train {

class ProcessGroup {
 public:
  // Joins the group; throws lfg::Error naming MASTER_ADDR:MASTER_PORT when the rendezvous fails or
  // times out (env.timeout_seconds), or when this build has no c10d backend for `device`.
  ProcessGroup(const DistributedEnv& env, const torch::Device& device);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Each gradient := (sum over ranks) / world size, in one all-reduce per ~64 MB bucket. A parameter
  // without a gradient on every rank keeps none; one with a gradient on some ranks only counts zeros
  // for the others.
  void average_gradients(const std::vector<torch::Tensor>& parameters);
  // Every parameter and buffer takes rank 0's values.
  void broadcast_from_main(torch::nn::Module& module);
  // The losses of the global batch: the mean over the ranks (each a mean over its equal share).
  StepLosses mean(const StepLosses& losses);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The group of a run of several processes, nullptr for one process.
std::unique_ptr<ProcessGroup> join_process_group(const DistributedEnv& env, const torch::Device& device);

}  // namespace lfg::train
