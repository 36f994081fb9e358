// `lfg4d run`: predict (recon/model/predictor.h), fuse and export a clip in one go. The prediction
// is kept in OUT/prediction.npz (and per-window results in OUT/prediction.cache, reused on a rerun);
// OUT/figure.png is the paper-style grid of the first window.
#include <memory>
#include <spdlog/spdlog.h>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/device_option.h"
#include "app/fuse_pipeline.h"
#include "recon/atomic_file.h"
#include "recon/bundled_model.h"
#include "recon/clip.h"
#include "recon/model/predictor.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction_io.h"
#include "render/figure_grid.h"
#include "render/image_io.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

struct RunCommand {
  std::string clip, model, out;
  ClipFlags clip_flags{10};
  int observed = 3, future = -1, stride = 0, threads = 0;
  bool bf16 = false;
  std::string device = "auto";
  FuseCommandOptions fuse;
};

void run_run(const RunCommand& c) {
  const fs::path model = c.model.empty() ? bundled_model_path() : fs::path(c.model);
  const Device device = resolve_device(c.device);
  const Clip clip = load_clip(c.clip, c.clip_flags.clip_options());
  Predictor predictor = Predictor::load(model);
  spdlog::info("{}: {}", model.string(), predictor.info().summary());
  PredictOptions options;
  options.observed = c.observed;
  options.future = c.future;
  options.stride = c.stride;
  options.threads = c.threads;
  options.bf16 = c.bf16;
  options.device = device;
  options.aspect = c.clip_flags.aspect_mode();
  options.cache_dir = fs::path(c.out) / "prediction.cache";
  ensure_writable_dir(c.out);
  PredictStats stats;
  Prediction prediction = predictor.predict(clip, options, {}, nullptr, &stats);
  std::printf("predicted %d windows (%d computed in %.1f s, %d reused) from %zu frames of %s\n", stats.windows,
              stats.computed, stats.seconds, stats.reused, clip.size(), clip.source.c_str());
  pose::RefineOptions refine;  // before saving, so prediction.npz holds the poses the scene was fused with
  refine.mode = pose::parse_refine_mode(c.fuse.pose_refine);
  pose::refine_poses_once(prediction, refine);
  save_prediction(prediction, fs::path(c.out) / "prediction.npz");
  fuse_and_write(prediction, c.fuse, c.out);
  // The paper-style grid of the first window (RGB, depth, semantics, motion of its observed and predicted frames).
  const fs::path figure = fs::path(c.out) / "figure.png";
  render::write_png(figure, render::make_figure(prediction, &clip, nullptr, render::FigureOptions{}));
  std::printf("wrote %s (window 0 of %d)\n", figure.string().c_str(), prediction.num_windows());
}

}  // namespace

void add_run(CLI::App& root) {
  auto* cmd = root.add_subcommand("run", "Predict, fuse and export a clip in one go");
  auto c = std::make_shared<RunCommand>();
  cmd->add_option("clip", c->clip, "Video file or folder of frames")->required();
  cmd->add_option("--model", c->model, "Weights (.safetensors; default: the bundled model)");
  cmd->add_option("--out", c->out, "Output folder")->required();
  add_model_clip_flags(*cmd, c->clip_flags);
  cmd->add_option("--observed", c->observed, "Observed frames per window (N)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--future", c->future, "Future frames per window (M; default: the checkpoint's, 0 for pi3)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stride", c->stride, "Sampled frames between window starts (default N-1: one frame of overlap)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", c->threads, "CPU threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--bf16", c->bf16, "Run the transformer trunk in bfloat16");
  add_device_option(*cmd, c->device);
  add_fuse_options(*cmd, c->fuse);
  cmd->footer("Writes OUT/prediction.npz, then the same scene folder and exports as lfg4d fuse (README, \"Output folder\").");
  cmd->callback([c] { run_run(*c); });
}

}  // namespace lfg::app
