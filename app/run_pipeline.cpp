#include "app/run_pipeline.h"


#include <algorithm>
#include <vector>

#include "recon/atomic_file.h"
#include "recon/clip.h"
#include "recon/disk_usage.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction_io.h"
#include "render/figure_grid.h"
#include "render/image_io.h"

namespace lfg::app {
namespace fs = std::filesystem;

void add_half_flag(CLI::App& cmd, bool& half) {
  cmd.add_flag("--half", half,
               "Store the maps of the prediction .npz as float16 (half the size, about 3 significant digits; every "
               "command reads them)");
}

void add_run_options(CLI::App& cmd, RunOptions& o) {
  add_model_flags(cmd, o.model);
  add_model_clip_flags(cmd, o.clip_flags);
  add_half_flag(cmd, o.half);
  add_fuse_options(cmd, o.fuse);
}

namespace {

// Every entry of OUT with its size, largest first, and the total.
uint64_t report_sizes(const fs::path& out, std::FILE* log) {
  std::vector<std::pair<uint64_t, std::string>> entries;
  uint64_t total = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const uint64_t bytes = disk_bytes(entry.path());
    entries.emplace_back(bytes, entry.path().filename().string() + (entry.is_directory() ? "/" : ""));
    total += bytes;
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::fprintf(log, "output sizes in %s:\n", out.string().c_str());
  for (const auto& [bytes, name] : entries) std::fprintf(log, "  %-24s %9s\n", name.c_str(), byte_text(bytes).c_str());
  std::fprintf(log, "  %-24s %9s\n", "total", byte_text(total).c_str());
  return total;
}

}  // namespace

RunSummary run_clip(Predictor& predictor, const fs::path& clip_path, const RunOptions& o, const fs::path& out,
                    std::FILE* log) {
  const Clip clip = load_clip(clip_path, o.clip_flags.clip_options());
  PredictOptions options = to_predict_options(o.model);
  options.aspect = o.clip_flags.aspect_mode();
  options.cache_dir = out / "prediction.cache";
  ensure_writable_dir(out);
  PredictStats stats;
  Prediction prediction = predictor.predict(clip, options, {}, nullptr, &stats);
  std::fprintf(log, "predicted %d windows (%d computed in %.1f s, %d reused) from %zu frames of %s\n", stats.windows,
               stats.computed, stats.seconds, stats.reused, clip.size(), clip.source.c_str());
  // Before saving, so prediction.npz holds the poses the scene was fused with.
  pose::refine_poses_once(prediction, o.fuse.pose_refine.options());
  save_prediction(prediction, out / "prediction.npz", o.half);
  fuse_and_write(prediction, o.fuse, out, log);
  // The paper-style grid of the first window (RGB, depth, semantics, motion of its observed and predicted frames).
  const fs::path figure = out / "figure.png";
  render::write_png(figure, render::make_figure(prediction, &clip, nullptr, render::FigureOptions{}));
  std::fprintf(log, "wrote %s (window 0 of %d)\n", figure.string().c_str(), prediction.num_windows());
  // The cache only serves an interrupted run; once everything is written it would store the prediction twice.
  fs::remove_all(options.cache_dir);

  RunSummary summary;
  summary.frames = static_cast<int>(clip.size());
  summary.windows = stats.windows;
  summary.computed = stats.computed;
  summary.reused = stats.reused;
  summary.predict_seconds = stats.seconds;
  summary.bytes = report_sizes(out, log);
  return summary;
}

}  // namespace lfg::app
