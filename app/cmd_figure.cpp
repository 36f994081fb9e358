// `lfg4d figure`: a paper-style grid of one window's frames (RGB, depth, semantics, motion, and the
// reference's maps), drawn on the CPU.
#include <iostream>
#include <memory>
#include <optional>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/number_checks.h"
#include "recon/clip.h"
#include "recon/prediction_io.h"
#include "render/figure_grid.h"
#include "recon/png_file.h"

namespace lfg::app {
namespace {

struct FigureCommand {
  std::string pred, clip, ref, out;
  ClipFlags clip_flags;
  int window = 0, cell_width = 320;
};

void run(const FigureCommand& opt) {
  refuse_output_over_input("--out", opt.out, {{"--pred", opt.pred}, {"--ref", opt.ref}, {"--clip", opt.clip}});
  const Prediction pred = load_prediction(opt.pred);
  std::optional<Clip> clip;
  if (!opt.clip.empty()) clip = load_clip(opt.clip, clip_options_for(pred, opt.clip_flags));
  std::optional<Prediction> ref;
  if (!opt.ref.empty()) ref = load_prediction(opt.ref);
  render::FigureOptions options;
  options.window = opt.window;
  options.cell_width = opt.cell_width;
  const cv::Mat figure = render::make_figure(pred, clip ? &*clip : nullptr, ref ? &*ref : nullptr, options);
  write_png(opt.out, figure);
  std::cout << "wrote " << opt.out << " (" << figure.cols << "x" << figure.rows << ", window " << opt.window << " of "
            << pred.num_windows() << ")\n";
}

}  // namespace

void add_figure(CLI::App& root) {
  auto* cmd = root.add_subcommand("figure", "Render a paper-style grid: RGB, depth, semantics, motion per frame");
  auto opt = std::make_shared<FigureCommand>();
  cmd->add_option("--pred", opt->pred, "Prediction .npz")->required();
  cmd->add_option("--clip", opt->clip, "The clip the prediction came from (RGB when the .npz has no images)");
  add_fps_flag(*cmd, opt->clip_flags);
  cmd->add_option("--ref", opt->ref, "Reference or ground truth .npz for extra columns");
  cmd->add_option("--out", opt->out, "Output PNG")->required();
  cmd->add_option("--window", opt->window, "Which window's frames form the rows")->capture_default_str();
  cmd->add_option("--cell-width", opt->cell_width, "Width of each cell in pixels")
      ->capture_default_str()
      ->check(number_in(32, 4096));
  cmd->footer("Observed frames are labelled blue; predicted future frames red with a dashed red outline.");
  cmd->callback([opt] { run(*opt); });
}

}  // namespace lfg::app
