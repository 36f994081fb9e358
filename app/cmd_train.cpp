#include <spdlog/spdlog.h>

#include <memory>

#include "app/commands.h"
#include "app/device_option.h"
#include "app/number_checks.h"
#include "recon/train/distributed_env.h"
#include "recon/train/trainer.h"

namespace lfg::app {

namespace {
struct TrainArgs {
  std::string config, out, checkpoint_dir;
  bool resume = false, quiet = false;
  int stop_after = 0;
  std::string device = "auto";
};
}  // namespace

void add_train(CLI::App& root) {
  auto* cmd = root.add_subcommand("train", "Distil a small LFG from teachers (synthetic world or teacher files)");
  auto args = std::make_shared<TrainArgs>();
  cmd->add_option("--config", args->config, "Training config .json (see recon/train/configs/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output weights .safetensors (rewritten at every checkpoint)")->required();
  cmd->add_option("--checkpoint-dir", args->checkpoint_dir, "Checkpoints, loss CSV and plot (default OUT.train)");
  cmd->add_flag("--resume", args->resume, "Continue from the checkpoint folder's last checkpoint");
  cmd->add_option("--stop-after", args->stop_after, "Stop after this many steps of this run (with a checkpoint)")
      ->check(non_negative_number());
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
  add_device_option(*cmd, args->device);
  cmd->footer(
      "Distributed: launch one process per GPU or CPU share the way torchrun or srun do (RANK, WORLD_SIZE,\n"
      "LOCAL_RANK, MASTER_ADDR, MASTER_PORT, or SLURM_PROCID/SLURM_NTASKS/SLURM_LOCALID with MASTER_ADDR); the\n"
      "config's batch is the global batch, split over the processes; rank 0 writes checkpoints and curves.");
  cmd->callback([args] {
    refuse_output_over_input("--out", args->out, {{"--config", args->config}});
    train::TrainOptions options;
    options.out = args->out;
    options.checkpoint_dir = args->checkpoint_dir;
    options.resume = args->resume;
    options.stop_after = args->stop_after;
    options.device = resolve_device(args->device);
    options.distributed = train::distributed_env();
    options.progress = !args->quiet && options.distributed.is_main();
    if (!options.distributed.is_main()) spdlog::set_level(spdlog::level::warn);  // rank 0 reports for all
    train::Trainer trainer(train::load_train_config(args->config), options);
    trainer.run();
  });
}

}  // namespace lfg::app
