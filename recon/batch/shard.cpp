#include "recon/batch/shard.h"

#include <cstdlib>

#include "recon/error.h"

namespace lfg::batch {

namespace {

// A whole number in 0..limit written in decimal and nothing else; throws naming `what`.
int whole_number(const std::string& text, const std::string& what, long long limit = 1000000000) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 10 ||
      std::stoll(text) > limit)
    throw Error(what + " is '" + text + "', not a whole number in 0.." + std::to_string(limit));
  return static_cast<int>(std::stoll(text));
}

Shard checked(int index, int count, const std::string& source, const std::string& what) {
  if (count < 1) throw Error(what + ": the number of shards must be at least 1");
  if (index >= count)
    throw Error(what + ": shard index " + std::to_string(index) + " is not below the number of shards " +
                std::to_string(count) + " (indices count from 0)");
  return Shard{index, count, source};
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw Error("--shard '" + text + "' is not I/N (for example 0/4)");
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

Shard detect_shard(const std::string& flag, int shards, const EnvironmentLookup& env) {
  if (!flag.empty()) {
    if (shards > 0) throw Error("--shards N is for Kubernetes' JOB_COMPLETION_INDEX; --shard I/N already says N");
    return parse_shard(flag);
  }
  if (const auto id = env("SLURM_ARRAY_TASK_ID")) {
    const auto count = env("SLURM_ARRAY_TASK_COUNT");
    if (!count) throw Error("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    if (const auto step = env("SLURM_ARRAY_TASK_STEP"); step && *step != "1")
      throw Error("SLURM_ARRAY_TASK_STEP is " + *step + ": run the batch as a contiguous array (--array=0-N)");
    int index = whole_number(*id, "SLURM_ARRAY_TASK_ID");
    if (const auto min = env("SLURM_ARRAY_TASK_MIN")) {
      const int first = whole_number(*min, "SLURM_ARRAY_TASK_MIN");
      if (index < first) throw Error("SLURM_ARRAY_TASK_ID " + *id + " is below SLURM_ARRAY_TASK_MIN " + *min);
      index -= first;
    }
    return checked(index, whole_number(*count, "SLURM_ARRAY_TASK_COUNT"), "slurm", "SLURM_ARRAY_TASK_ID " + *id);
  }
  if (const auto index = env("JOB_COMPLETION_INDEX")) {
    if (shards < 1)
      throw Error("JOB_COMPLETION_INDEX is set: give --shards N, the Indexed Job's completions");
    return checked(whole_number(*index, "JOB_COMPLETION_INDEX"), shards, "kubernetes",
                   "JOB_COMPLETION_INDEX " + *index + " with --shards " + std::to_string(shards));
  }
  if (shards > 0)
    throw Error("--shards " + std::to_string(shards) +
                " needs JOB_COMPLETION_INDEX (a Kubernetes Indexed Job); use --shard I/N elsewhere");
  return Shard{};
}

std::vector<size_t> shard_positions(size_t clips, const Shard& shard) {
  std::vector<size_t> positions;
  for (size_t i = static_cast<size_t>(shard.index); i < clips; i += static_cast<size_t>(shard.count)) positions.push_back(i);
  return positions;
}

}  // namespace lfg::batch
