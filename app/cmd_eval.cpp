// `lfg4d eval`: scores a prediction against ground truth and prints a table or JSON.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "recon/metrics/evaluate.h"
#include "recon/prediction_io.h"

namespace lfg::app {
namespace {
struct EvalCommand {
  std::string pred, gt;
  bool json = false;
};
}  // namespace

void add_eval(CLI::App& root) {
  auto* cmd = root.add_subcommand("eval", "Score a prediction against ground truth (depth, pose, semantics, motion)");
  auto opt = std::make_shared<EvalCommand>();
  cmd->add_option("--pred", opt->pred, "Prediction .npz (lfg4d predict)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--gt", opt->gt, "Ground truth .npz (lfg4d synth)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", opt->json, "Print JSON instead of a table");
  cmd->footer(std::string(metrics::kEvalJsonKeys) + "\n");
  cmd->callback([opt] {
    const Prediction pred = load_prediction(opt->pred);
    const Prediction gt = load_prediction(opt->gt);
    const metrics::EvalReport report = metrics::evaluate(pred, gt, opt->pred, opt->gt);
    if (opt->json) std::cout << metrics::report_json(report).dump(2) << "\n";
    else std::cout << metrics::report_table(report);
  });
}

}  // namespace lfg::app
