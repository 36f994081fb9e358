// `lfg4d fuse`: a prediction (or a gt.npz from `lfg4d synth`, a perfect prediction) -> scene folder
// with splats and exports (layout in docs/fusion-and-outputs.md, "Output folder").
#include <memory>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/fusion_flags.h"
#include "app/pipeline_report.h"
#include "pipeline/pipeline.h"
#include "recon/prediction_io.h"

namespace lfg::app {
namespace {

struct FuseCommand {
  std::string pred, clip, out;
  ClipFlags clip_flags;
  FuseCommandOptions fuse;
};

void run_fuse(const FuseCommand& c) {
  Prediction prediction = load_prediction(c.pred);
  pipeline::Options options = to_pipeline_options(c.fuse, c.out);
  options.decode = clip_options_for(prediction, c.clip_flags);  // the colours' clip, read as the prediction was
  const pipeline::Result r = pipeline::run(pipeline::Input::predicted(std::move(prediction), c.pred, c.clip), options);
  print_fusion(r, options, stdout);
  print_exports(r, stdout);
}

}  // namespace

void add_fuse(CLI::App& root) {
  auto* cmd = root.add_subcommand("fuse", "Fuse a prediction (or a gt.npz) into a 4D scene, splats and exports");
  auto c = std::make_shared<FuseCommand>();
  cmd->add_option("--pred", c->pred, "Prediction .npz (or gt.npz from lfg4d synth)")->required();
  cmd->add_option("--clip", c->clip, "The clip the prediction came from (colours, when the prediction has no images)");
  add_fps_flag(*cmd, c->clip_flags);
  cmd->add_option("--out", c->out, "Output folder")->required();
  add_fuse_options(*cmd, c->fuse);
  cmd->footer(
      "Windows are chained by robust Sim(3) fits on the frames they share (pixels that move, sky, low confidence\n"
      "and depth edges left out). A window sharing no frame with the previous one is an error; --allow-gaps\n"
      "starts a new segment instead. See docs/fusion-and-outputs.md (\"Output folder\") for what is written.");
  cmd->callback([c] { run_fuse(*c); });
}

}  // namespace lfg::app
