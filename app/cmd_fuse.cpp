// `lfg4d fuse`: a prediction (or a gt.npz from `lfg4d synth`, a perfect prediction) -> scene folder
// with splats and exports (layout in docs/fusion-and-outputs.md, "Output folder").
#include <memory>
#include <spdlog/spdlog.h>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/fuse_pipeline.h"
#include "recon/clip.h"
#include "recon/fusion/clip_colours.h"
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
  const bool has_images = std::all_of(prediction.frames.begin(), prediction.frames.end(), [](const auto& f) { return !f.image.empty(); });
  if (!c.clip.empty() && !has_images) {
    const Clip clip = load_clip(c.clip, clip_options_for(prediction, c.clip_flags));
    if (const int missing = fusion::attach_clip_images(prediction, clip); missing > 0)
      spdlog::warn("{}: {} of {} frames have no matching clip frame and stay grey", c.clip, missing, prediction.frames.size());
  } else if (c.clip.empty() && !has_images) {
    spdlog::warn("{}: no images in the prediction and no --clip: points are grey", c.pred);
  }
  fuse_and_write(prediction, c.fuse, c.out);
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
