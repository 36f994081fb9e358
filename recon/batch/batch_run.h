#pragma once
// Runs the clips of a batch into one folder, resumably: each clip is computed in OUT/.partial/NAME
// (kept when the clip fails or the process is killed, so a rerun resumes its per-window cache) and
// renamed to OUT/NAME once complete, with OUT/NAME/batch_clip.json recording its fingerprint and
// figures. A clip whose folder records the current fingerprint is skipped; a failing clip is reported
// and the others carry on. K jobs run K clips at once, the threads divided between them. The batch
// replaces or clears only folders it wrote (recon/batch/output_layout.h): anything else in the way of
// a clip fails that clip.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "recon/batch/manifest.h"
#include "recon/batch/shard.h"

namespace lfg::batch {

// What running one clip reports back.
struct ClipFigures {
  int frames = 0, windows = 0;
};

// Runs one clip into `out` (an empty or partial folder) with `threads` CPU threads, writing its log to
// `log`; throws lfg::Error on failure. Each job gets its own runner (make_runner(job)), so a runner
// may keep state such as loaded weights.
using ClipRunner = std::function<ClipFigures(const ClipEntry& clip, const std::filesystem::path& out, int threads,
                                             std::FILE* log)>;
using RunnerFactory = std::function<ClipRunner(int job)>;
// The fingerprint of a clip under the batch's weights and options (fingerprint.h).
using Fingerprinter = std::function<std::string(const ClipEntry& clip)>;

struct BatchOptions {
  std::filesystem::path out;
  int jobs = 1;
  int threads = 0;  // for all jobs together; 0 = every core
};

struct ClipResult {
  std::string name, source, ground_truth;
  std::string status;  // "done" (computed now), "skipped" (done before), "failed"
  std::string error;   // failed: the message
  std::string note;    // e.g. why no ATE
  double seconds = 0;  // this run's (0 for a skipped clip)
  ClipFigures figures;
  std::optional<double> ate;  // whole-clip ATE against ground_truth (recon/metrics/scene_eval.h)
  uint64_t bytes = 0;         // of the clip's output folder
};

struct BatchResult {
  std::vector<ClipResult> clips;  // in manifest order
  Shard shard;
  size_t manifest_clips = 0;
  int jobs = 1, threads_per_job = 0;
  double seconds = 0;
  int count(const std::string& status) const;
};

// Clip `positions` of `clips` (shard_positions). Per clip a line on stderr as it finishes.
BatchResult run_batch(const std::vector<ClipEntry>& clips, const std::vector<size_t>& positions, const Shard& shard,
                      const Fingerprinter& fingerprint, const RunnerFactory& make_runner, const BatchOptions& options);

// The whole-clip ATE of a scene folder against a ground-truth file (gt.npz or KITTI poses.txt), by
// `lfg4d eval --scene`'s code.
double scene_ate(const std::filesystem::path& scene_dir, const std::filesystem::path& ground_truth);

// Where the summary of `shard` goes: OUT/batch_summary.json, or OUT/batch_summary.shard-I-of-N.json.
std::filesystem::path summary_path(const std::filesystem::path& out, const Shard& shard);

}  // namespace lfg::batch
