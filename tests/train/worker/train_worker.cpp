// One rank of the distributed-training test (tests/train/train_distributed_test.cpp), launched like
// torchrun launches a process (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT in the environment):
//   train_worker CONFIG.json DIR STOP_AFTER
// trains with OUT = DIR/w.safetensors and checkpoints in DIR/train (rank 0 writes them), then every
// rank writes its own weights to DIR/rank-R.safetensors so the test can compare the ranks.
#include <cstdio>
#include <exception>
#include <string>

#include "recon/train/trainer.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: train_worker CONFIG.json DIR STOP_AFTER\n");
    return 2;
  }
  try {
    using namespace lfg::train;
    const std::filesystem::path dir = argv[2];
    TrainOptions options;
    options.out = dir / "w.safetensors";
    options.checkpoint_dir = dir / "train";
    options.stop_after = std::stoi(argv[3]);
    options.progress = false;
    options.distributed = distributed_env();
    Trainer trainer(load_train_config(argv[1]), options);
    trainer.run();
    trainer.write_weights(dir / ("rank-" + std::to_string(options.distributed.rank) + ".safetensors"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "train_worker: %s\n", e.what());
    return 1;
  }
  return 0;
}
