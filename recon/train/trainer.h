#pragma once
// The distillation loop (torch-free interface): a student LFG sees the first N frames of each clip
// and is trained to predict all N + M frames against the teachers (see samples.h), with AdamW, the
// warm-up + cosine schedule, gradient clipping and the staged losses of train_config.h.
//
// Checkpoint folder (TrainOptions::checkpoint_dir, default OUT.train/): weights-STEP.safetensors
// (a complete model file), optimizer-STEP.pt, losses.csv, losses.png and state.json (written last,
// naming the step and the files; the config must match on resume). Every checkpoint also rewrites
// OUT, so a stopped run leaves usable weights. Each step's data, augmentation and dropout depend
// only on the config and the step index, so a resumed run takes exactly the steps an uninterrupted
// run would.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "recon/model/device.h"
#include "recon/train/distributed_env.h"
#include "recon/train/samples.h"
#include "recon/train/train_config.h"

namespace lfg::train {

struct TrainOptions {
  std::filesystem::path out;             // final weights (.safetensors)
  std::filesystem::path checkpoint_dir;  // empty: OUT.train next to OUT
  bool resume = false;                   // continue from the checkpoint folder's state
  int stop_after = 0;                    // > 0: stop (with a checkpoint) after this many steps of this run
  bool progress = true;                  // progress bar on stderr
  Device device = Device::Cpu;           // CUDA: bf16 autocast over float32 weights
  // Several processes (recon/train/distributed.h): gradients averaged every step, rank r takes
  // items r, r + W, ... of each step's batch, only rank 0 validates and writes.
  DistributedEnv distributed;
};

struct StepLosses {
  double total = 0;
  std::vector<double> terms;  // LossTerms::names() order
};

class Trainer {
 public:
  // Builds the student (random weights from config.init_seed, or config.init); with
  // options.resume, loads the checkpoint. Throws lfg::Error naming the file on failure.
  Trainer(TrainConfig config, TrainOptions options);
  ~Trainer();

  int step() const;  // steps done
  // One optimiser step on `batch` at the current step's learning rate and stage.
  StepLosses train_step(const std::vector<TrainSample>& batch);
  // Losses on `samples` in eval mode, without gradients (the current stage's terms).
  StepLosses evaluate(const std::vector<TrainSample>& samples);
  void save_checkpoint();
  // The current weights as a complete model file, on any rank (tests compare the ranks with it).
  void write_weights(const std::filesystem::path& path);
  // Streams data from the config's source until the last step (or options.stop_after), with
  // validation, checkpoints, the loss log and the progress bar; finally writes OUT.
  void run();

  static const std::vector<std::string>& term_names();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfg::train
