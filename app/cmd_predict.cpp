// `lfg4d predict`: runs a pi3 / LFG checkpoint over a clip in overlapping windows and writes the
// predictions (.npz, recon/prediction_io.h). Resumable through a per-window cache beside the output.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/depth_flags.h"
#include "app/device_option.h"
#include "app/model_flags.h"
#include "app/fusion_flags.h"
#include "app/run_clip.h"
#include "app/semantics_flags.h"
#include "pipeline/pipeline.h"
#include "recon/model/predictor.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

struct PredictCommand {
  ModelFlags model;
  SemanticsFlags semantics;
  DepthFlags depth;
  std::string input, out, cache;
  ClipFlags clip;
  bool no_cache = false, half = false;
  PoseRefineFlags pose_refine;
};

// "[#####.....] 3/10 windows  1.2 frames/s  ETA 0:42" on a terminal; nothing otherwise.
class ProgressBar {
 public:
  ProgressBar(int frames_per_window) : frames_per_window_(frames_per_window), enabled_(isatty(STDERR_FILENO)) {}
  void update(int done, int total) {
    if (!enabled_) return;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fps = seconds > 0 ? done * frames_per_window_ / seconds : 0;
    const int eta = done > 0 ? static_cast<int>(seconds / done * (total - done)) : 0;
    const int width = 30, filled = total > 0 ? width * done / total : width;
    std::fprintf(stderr, "\r[%s%s] %d/%d windows  %.2f frames/s  ETA %d:%02d ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total, fps, eta / 60, eta % 60);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  int frames_per_window_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void run_predict(const PredictCommand& opt) {
  const std::string model = model_path(opt.model).string();
  refuse_output_over_input("--out", opt.out, {{"--input", opt.input}, {"--model", model}});
  pipeline::Options options;
  options.decode = opt.clip.clip_options();
  options.predict = to_predict_options(opt.model);
  options.predict.aspect = opt.clip.aspect_mode();
  if (!opt.no_cache) options.predict.cache_dir = opt.cache.empty() ? opt.out + ".cache" : opt.cache;
  options.refine = opt.pose_refine.options();
  options.travel = pipeline::parse_travel(opt.pose_refine.travel);
  options.semantics = opt.semantics.semantics();
  options.depth = opt.depth.depth();
  options.last = pipeline::Stage::Refine;
  options.prediction_file = opt.out;
  options.half = opt.half;
  Predictor predictor = load_predictor(opt.model);
  ProgressBar bar(opt.model.observed);
  pipeline::Callbacks callbacks;
  callbacks.on_window = [&](int done, int total) { bar.update(done, total); };
  const pipeline::Result r = pipeline::run(pipeline::Input::clip_file(opt.input), options,
                                            {pipeline::given(predictor), opt.semantics.loader()}, callbacks);
  const Prediction& prediction = r.prediction;
  const PredictStats& stats = r.predict_stats;
  std::cout << "wrote " << opt.out << ": " << prediction.frames.size() << " frames (" << stats.windows << " windows of "
            << prediction.observed << " observed + " << prediction.future << " future) at " << r.network_view.width << "x"
            << r.network_view.height << " on the " << device_name(options.predict.device) << " from " << r.clip.size()
            << " sampled frames of " << r.clip.source << "\n"
            << stats.computed << " windows computed";
  if (stats.computed > 0)
    std::printf(" in %.1f s (%.2f s per window, %.2f observed frames/s)", stats.seconds, stats.seconds / stats.computed,
                stats.computed * prediction.observed / stats.seconds);
  const fs::path& cache = options.predict.cache_dir;
  std::cout << ", " << stats.reused << " reused from the cache" << (cache.empty() ? "" : " " + cache.string()) << "\n";
}

}  // namespace

void add_predict(CLI::App& root) {
  auto* cmd = root.add_subcommand("predict", "Run the LFG / pi3 model over a clip in windows and write predictions (.npz)");
  auto opt = std::make_shared<PredictCommand>();
  cmd->add_option("--input", opt->input, "Video file or folder of frames")->required();
  cmd->add_option("--out", opt->out, "Output prediction .npz")->required();
  add_model_flags(*cmd, opt->model);
  add_semantics_flags(*cmd, opt->semantics);
  add_depth_flag(*cmd, opt->depth);
  add_model_clip_flags(*cmd, opt->clip);
  add_half_flag(*cmd, opt->half);
  cmd->add_option("--cache", opt->cache, "Per-window cache folder for resuming (default OUT.cache)");
  cmd->add_flag("--no-cache", opt->no_cache, "Do not read or write the per-window cache");
  add_pose_refine_options(*cmd, opt->pose_refine);
  cmd->footer(
      "Every window's N observed and M predicted frames are written, window-major, with their source frame\n"
      "indices and times (future frame j: the source frame on sampling tick last observed + j, is_future = 1,\n"
      "predicted_from = the window's last observed frame). A rerun with the same weights and options reuses\n"
      "finished windows.");
  cmd->callback([opt] { run_predict(*opt); });
}

}  // namespace lfg::app
