#pragma once
// Which clips of a batch this process takes, so one Slurm job array or one Kubernetes Indexed Job
// processes a fleet with no coordinator: shard I of N takes clips I, I+N, I+2N, ... of the manifest
// (every process reads the same manifest, so the shards are disjoint and together hold every clip).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lfg::batch {

struct Shard {
  int index = 0, count = 1;  // 0 <= index < count
  std::string source = "none";  // where it came from: "none", "--shard", "slurm", "kubernetes"
};

// "I/N" with 0 <= I < N; throws lfg::UsageError saying what is wrong.
Shard parse_shard(const std::string& text);

// Reads one environment variable; std::getenv in the program, a table in tests.
using EnvironmentLookup = std::function<std::optional<std::string>(const std::string& name)>;
EnvironmentLookup process_environment();

// The shard of this process: `flag` (--shard I/N) when given, even empty (a scheduler's index that
// says otherwise is warned about); else Slurm's SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (the
// index counted from SLURM_ARRAY_TASK_MIN when set, so --array=1-4 works; arrays with a step are
// refused); else Kubernetes' JOB_COMPLETION_INDEX with `shards` (--shards N, the Job's completions);
// else the whole manifest. Throws lfg::UsageError naming the variable or flag that is malformed, out
// of range, missing its partner, or given with a scheduler it does not belong to.
Shard detect_shard(const std::optional<std::string>& flag, int shards, const EnvironmentLookup& environment);

// Positions in a manifest of `clips` entries that `shard` takes, in order.
std::vector<size_t> shard_positions(size_t clips, const Shard& shard);

}  // namespace lfg::batch
