#include "app/commands.h"

namespace lfg::app {

void add_eval(CLI::App& root) {
  auto* cmd = root.add_subcommand("eval", "Score a prediction against ground truth (depth, pose, semantics, motion)");
  static std::string pred, gt;
  static bool json = false;
  cmd->add_option("--pred", pred, "Prediction .npz")->required();
  cmd->add_option("--gt", gt, "Ground truth .npz (from lfg4d synth)")->required();
  cmd->add_flag("--json", json, "Print JSON instead of a table");
  cmd->callback([] { not_built("eval"); });
}

}  // namespace lfg::app
