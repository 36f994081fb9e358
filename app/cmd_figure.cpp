#include "app/commands.h"

namespace lfg::app {

void add_figure(CLI::App& root) {
  auto* cmd = root.add_subcommand("figure", "Render a paper-style grid: RGB, depth, semantics, motion per frame");
  static std::string pred, clip, ref, out;
  cmd->add_option("--pred", pred, "Prediction .npz")->required();
  cmd->add_option("--clip", clip, "The clip the prediction came from");
  cmd->add_option("--ref", ref, "Reference or ground truth .npz for extra columns");
  cmd->add_option("--out", out, "Output PNG")->required();
  cmd->callback([] { not_built("figure"); });
}

}  // namespace lfg::app
