#include "app/commands.h"

namespace lfg::app {

void add_train(CLI::App& root) {
  auto* cmd = root.add_subcommand("train", "Distil a small LFG from teachers (synthetic world or teacher files)");
  static std::string config, out;
  cmd->add_option("--config", config, "Training config .json")->required();
  cmd->add_option("--out", out, "Output weights .safetensors")->required();
  cmd->callback([] { not_built("train"); });
}

}  // namespace lfg::app
