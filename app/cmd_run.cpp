#include "app/commands.h"

namespace lfg::app {

void add_run(CLI::App& root) {
  auto* cmd = root.add_subcommand("run", "Predict, fuse and export a clip in one go");
  static std::string clip, model, out;
  cmd->add_option("clip", clip, "Video file or folder of frames")->required();
  cmd->add_option("--model", model, "Weights (.safetensors; default: the bundled model)");
  cmd->add_option("--out", out, "Output folder")->required();
  cmd->callback([] { not_built("run"); });
}

}  // namespace lfg::app
