// `lfg4d run`: predict (recon/model/predictor.h), fuse and export a clip in one go (app/run_clip.h).
// The prediction is kept in OUT/prediction.npz; per-window results wait in OUT/prediction.cache until
// the run is complete, so an interrupted run resumes (a long clip's finished parts too); OUT/figure.png is the paper-style grid of the
// first window.
#include <memory>

#include "app/commands.h"
#include "app/batch_jobs.h"
#include "app/run_clip.h"
#include "recon/batch/fingerprint.h"

namespace lfg::app {
namespace {

struct RunCommand {
  std::string clip, out;
  RunOptions options;
};

}  // namespace

void add_run(CLI::App& root) {
  auto* cmd = root.add_subcommand("run", "Predict, fuse and export a clip in one go");
  auto c = std::make_shared<RunCommand>();
  cmd->add_option("clip", c->clip, "Video file or folder of frames")->required();
  cmd->add_option("--out", c->out, "Output folder")->required();
  add_run_options(*cmd, c->options);
  cmd->footer("Writes OUT/prediction.npz, then the same scene folder and exports as lfg4d fuse (docs/fusion-and-outputs.md, \"Output folder\").");
  cmd->callback([c, cmd] {
    Predictor predictor = load_predictor(c->options.model);
    // A long clip's parts already written by a run of the same clip, weights and options are kept.
    RunOptions o = c->options;
    o.parts.fingerprint = batch::clip_fingerprint({c->clip}, predictor.info().fingerprint, run_options_text(*cmd));
    run_clip({pipeline::given(predictor), o.semantics.loader()}, c->clip, o, c->out);
  });
}

}  // namespace lfg::app
