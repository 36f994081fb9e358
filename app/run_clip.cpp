#include "app/run_clip.h"


#include <sys/resource.h>

#include <algorithm>
#include <vector>

#include "app/pipeline_report.h"
#include "pipeline/pipeline.h"
#include "recon/atomic_file.h"
#include "recon/disk_usage.h"
#include "render/figure_grid.h"
#include "recon/png_file.h"

namespace lfg::app {
namespace fs = std::filesystem;

void add_half_flag(CLI::App& cmd, bool& half) {
  cmd.add_flag("--half", half,
               "Store the maps of the prediction .npz as float16 (half the size, about 3 significant digits; every "
               "command reads them)");
}

void add_run_options(CLI::App& cmd, RunOptions& o) {
  add_model_flags(cmd, o.model);
  add_semantics_flags(cmd, o.semantics);
  add_depth_flag(cmd, o.depth);
  add_model_clip_flags(cmd, o.clip_flags);
  add_half_flag(cmd, o.half);
  add_fuse_options(cmd, o.fuse);
  cmd.add_option("--part-frames", o.parts.frames,
                 "A clip longer than this many sampled frames runs in parts of this many, each its own scene folder "
                 "(OUT/part-000, ...; OUT/parts.json indexes them, and `lfg4d view OUT` opens them), so memory stays "
                 "that of one part; 0 = always one scene")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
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

RunSummary run_clip(const pipeline::Models& models, const fs::path& clip_path, const RunOptions& o, const fs::path& out,
                    std::FILE* log) {
  pipeline::Options options = to_pipeline_options(o.fuse, out);
  options.decode = o.clip_flags.clip_options();
  options.predict = to_predict_options(o.model);
  options.predict.aspect = o.clip_flags.aspect_mode();
  options.semantics = o.semantics.semantics();
  options.depth = o.depth.depth();
  options.predict.cache_dir = out / "prediction.cache";
  options.prediction_file = out / "prediction.npz";
  options.half = o.half;
  options.remove_cache_when_done = true;
  ensure_writable_dir(out);
  const pipeline::ClipRun run = pipeline::run_clip_in_parts(
      clip_path, options, o.parts, models, {}, [&](int part, const pipeline::Result& r) {
        const PredictStats& stats = r.predict_stats;
        if (part >= 0) {
          // The process's peak so far, part by part: what a long clip's parts keep it to.
          rusage usage{};
          getrusage(RUSAGE_SELF, &usage);
          std::fprintf(log, "part %d (peak memory so far %s):\n", part, byte_text(1024ull * usage.ru_maxrss).c_str());
        }
        std::fprintf(log, "predicted %d windows (%d computed in %.1f s, %d reused) from %zu frames of %s\n", stats.windows,
                     stats.computed, stats.seconds, stats.reused, r.clip.size(), r.clip.source.c_str());
        print_fusion(r, options, log);
        print_exports(r, log);
        if (part > 0) return;  // the figure is the clip's first window's
        // The paper-style grid of the first window (RGB, depth, semantics, motion of its observed and predicted frames).
        const fs::path figure = out / "figure.png";
        write_png(figure, render::make_figure(r.prediction, &r.clip, nullptr, render::FigureOptions{}));
        std::fprintf(log, "wrote %s (window 0 of %d)\n", figure.string().c_str(), r.prediction.num_windows());
      });
  if (run.in_parts)
    std::fprintf(log, "the clip ran in %zu parts of at most %d frames, each its own scene folder; %s indexes them\n",
                 run.index.parts.size(), run.index.part_frames, (out / pipeline::kPartsIndexFile).string().c_str());

  RunSummary summary;
  summary.frames = run.frames;
  summary.parts = run.in_parts ? static_cast<int>(run.index.parts.size()) : 0;
  summary.windows = run.predict.windows;
  summary.computed = run.predict.computed;
  summary.reused = run.predict.reused;
  summary.predict_seconds = run.predict.seconds;
  summary.bytes = report_sizes(out, log);
  return summary;
}

}  // namespace lfg::app
