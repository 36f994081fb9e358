#include "app/commands.h"

namespace lfg::app {

void add_fuse(CLI::App& root) {
  auto* cmd = root.add_subcommand("fuse", "Fuse a prediction (or a gt.npz) into a 4D scene, splats and exports");
  static std::string pred, clip, out;
  cmd->add_option("--pred", pred, "Prediction .npz (or gt.npz from lfg4d synth)")->required();
  cmd->add_option("--clip", clip, "The clip the prediction came from (for colours)");
  cmd->add_option("--out", out, "Output folder")->required();
  cmd->callback([] { not_built("fuse"); });
}

}  // namespace lfg::app
