#pragma once
// What `lfg4d run` and `lfg4d batch` share: the run options on the command line (declared once here)
// and one clip through the whole pipeline into one output folder, with the figure and a size report.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/clip_flags.h"
#include "app/depth_flags.h"
#include "app/fusion_flags.h"
#include "app/model_flags.h"
#include "app/semantics_flags.h"
#include "pipeline/clip_parts.h"
#include "recon/model/window_predictor.h"

namespace lfg::app {

struct RunOptions {
  ModelFlags model;
  SemanticsFlags semantics;
  DepthFlags depth;
  ClipFlags clip_flags{10};
  bool half = false;
  FuseCommandOptions fuse;
  pipeline::PartsOptions parts;
};

// --half: float16 maps in the prediction .npz (`predict` and `run`).
void add_half_flag(CLI::App& cmd, bool& half);
// Every option of `run` except the clip and --out (--threads is declared here too).
void add_run_options(CLI::App& cmd, RunOptions& options);

struct RunSummary {
  int frames = 0, windows = 0, computed = 0, reused = 0;
  int parts = 0;  // 0: one scene folder; else OUT/part-000 ... and OUT/parts.json
  double predict_seconds = 0;
  uint64_t bytes = 0;  // of everything the run left in OUT
};

// The pipeline (pipeline/pipeline.h) from the clip to the exports, resuming from OUT/prediction.cache
// and removing it once everything is written (OUT/prediction.npz holds the same frames, with the
// refined poses the scene was fused with); then OUT/figure.png, the paper-style grid of the first
// window. A clip longer than options.parts.frames runs in parts (pipeline/clip_parts.h), each part's
// folder laid out the same way. Reports each stage and each output's size, and the total, to `log`.
RunSummary run_clip(const pipeline::Models& models, const std::filesystem::path& clip, const RunOptions& options,
                    const std::filesystem::path& out, std::FILE* log = stdout);

}  // namespace lfg::app
