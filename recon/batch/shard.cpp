#include "recon/batch/shard.h"

#include <spdlog/spdlog.h>

#include <cstdlib>

#include "recon/error.h"

namespace lfg::batch {

namespace {

// A whole number in 0..limit written in decimal and nothing else; throws naming `what`.
int whole_number(const std::string& text, const std::string& what, long long limit = 1000000000) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 10 ||
      std::stoll(text) > limit)
    throw UsageError(what + " is '" + text + "', not a whole number in 0.." + std::to_string(limit));
  return static_cast<int>(std::stoll(text));
}

Shard checked(int index, int count, const std::string& source, const std::string& what) {
  if (count < 1) throw UsageError(what + ": the number of shards must be at least 1");
  if (index >= count)
    throw UsageError(what + ": shard index " + std::to_string(index) + " is not below the number of shards " +
                std::to_string(count) + " (indices count from 0)");
  return Shard{index, count, source};
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw UsageError("--shard '" + text + "' is not I/N (for example 0/4)");
  const std::string what = "--shard " + text;
  return checked(whole_number(text.substr(0, slash), what + ": I"), whole_number(text.substr(slash + 1), what + ": N"),
                 "--shard", what);
}

EnvironmentLookup process_environment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* value = std::getenv(name.c_str());
    if (!value) return std::nullopt;
    return std::string(value);
  };
}

Shard detect_shard(const std::optional<std::string>& flag, int shards, const EnvironmentLookup& env) {
  const auto slurm_id = env("SLURM_ARRAY_TASK_ID"), slurm_count = env("SLURM_ARRAY_TASK_COUNT"),
             k8s_index = env("JOB_COMPLETION_INDEX");
  if (flag) {
    if (shards > 0) throw UsageError("--shards N is for Kubernetes' JOB_COMPLETION_INDEX; --shard I/N already says N");
    const Shard s = parse_shard(*flag);
    // The flag wins (a shard rerun by hand inside an array job), but a scheduler's index beside it is
    // worth a word: two processes may then be running one shard.
    for (const char* name : {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"})
      if (const auto value = env(name)) spdlog::warn("--shard {} is used, not {}={}", *flag, name, printable_excerpt(*value));
    return s;
  }
  if (slurm_count && !slurm_id) throw UsageError("SLURM_ARRAY_TASK_COUNT is set but SLURM_ARRAY_TASK_ID is not");
  if (slurm_id) {
    if (!slurm_count) throw UsageError("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    if (shards > 0)
      throw UsageError("--shards " + std::to_string(shards) + " is for Kubernetes' JOB_COMPLETION_INDEX; this Slurm array "
                       "says the number of shards (SLURM_ARRAY_TASK_COUNT " + *slurm_count + ")");
    if (k8s_index) throw UsageError("both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX are set: which scheduler is this?");
    if (const auto step = env("SLURM_ARRAY_TASK_STEP"); step && *step != "1")
      throw UsageError("SLURM_ARRAY_TASK_STEP is " + *step + ": run the batch as a contiguous array (--array=0-N)");
    int index = whole_number(*slurm_id, "SLURM_ARRAY_TASK_ID");
    if (const auto min = env("SLURM_ARRAY_TASK_MIN")) {
      const int first = whole_number(*min, "SLURM_ARRAY_TASK_MIN");
      if (index < first) throw UsageError("SLURM_ARRAY_TASK_ID " + *slurm_id + " is below SLURM_ARRAY_TASK_MIN " + *min);
      index -= first;
    }
    return checked(index, whole_number(*slurm_count, "SLURM_ARRAY_TASK_COUNT"), "slurm", "SLURM_ARRAY_TASK_ID " + *slurm_id);
  }
  if (k8s_index) {
    if (shards < 1) throw UsageError("JOB_COMPLETION_INDEX is set: give --shards N, the Indexed Job's completions");
    return checked(whole_number(*k8s_index, "JOB_COMPLETION_INDEX"), shards, "kubernetes",
                   "JOB_COMPLETION_INDEX " + *k8s_index + " with --shards " + std::to_string(shards));
  }
  if (shards > 0)
    throw UsageError("--shards " + std::to_string(shards) +
                     " needs JOB_COMPLETION_INDEX (a Kubernetes Indexed Job); use --shard I/N elsewhere");
  return Shard{};
}

std::vector<size_t> shard_positions(size_t clips, const Shard& shard) {
  std::vector<size_t> positions;
  for (size_t i = static_cast<size_t>(shard.index); i < clips; i += static_cast<size_t>(shard.count)) positions.push_back(i);
  return positions;
}

}  // namespace lfg::batch
