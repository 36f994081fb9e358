#pragma once
// What `lfg4d run` and `lfg4d batch` share: the run options on the command line (declared once here)
// and the step clip -> prediction -> fused scene + exports + figure in one output folder.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/clip_flags.h"
#include "app/fuse_pipeline.h"
#include "app/model_flags.h"
#include "recon/model/predictor.h"

namespace lfg::app {

struct RunOptions {
  ModelFlags model;
  ClipFlags clip_flags{10};
  bool half = false;
  FuseCommandOptions fuse;
};

// --half: float16 maps in the prediction .npz (`predict` and `run`).
void add_half_flag(CLI::App& cmd, bool& half);
// Every option of `run` except the clip and --out (--threads is declared here too).
void add_run_options(CLI::App& cmd, RunOptions& options);

struct RunSummary {
  int frames = 0, windows = 0, computed = 0, reused = 0;
  double predict_seconds = 0;
  uint64_t bytes = 0;  // of everything the run left in OUT
};

// Predicts (resuming from OUT/prediction.cache), refines the poses, writes OUT/prediction.npz, fuses
// and exports, draws OUT/figure.png, then removes the per-window cache (prediction.npz holds the same
// frames) and reports each output's size and the total to `log`.
RunSummary run_clip(Predictor& predictor, const std::filesystem::path& clip, const RunOptions& options,
                    const std::filesystem::path& out, std::FILE* log = stdout);

}  // namespace lfg::app
