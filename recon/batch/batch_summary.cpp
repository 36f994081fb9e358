#include "recon/batch/batch_summary.h"

#include <cstdio>

#include "recon/disk_usage.h"

namespace lfg::batch {

nlohmann::json summary_json(const BatchResult& result) {
  nlohmann::json clips = nlohmann::json::array();
  for (const ClipResult& c : result.clips)
    clips.push_back({{"name", c.name},
                     {"source", c.source},
                     {"status", c.status},
                     {"seconds", c.seconds},
                     {"frames", c.figures.frames},
                     {"windows", c.figures.windows},
                     {"ate", c.ate ? nlohmann::json(*c.ate) : nlohmann::json(nullptr)},
                     {"ground_truth", c.ground_truth.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.ground_truth)},
                     {"bytes", c.bytes},
                     {"error", c.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.error)},
                     {"note", c.note.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.note)}});
  const int computed = result.count("done");
  return {{"format", "lfg4d-batch-summary"},
          {"version", 1},
          {"shard", {{"index", result.shard.index}, {"count", result.shard.count}, {"from", result.shard.source}}},
          {"manifest_clips", result.manifest_clips},
          {"jobs", result.jobs},
          {"threads_per_job", result.threads_per_job},
          {"seconds", result.seconds},
          {"done", computed},
          {"skipped", result.count("skipped")},
          {"failed", result.count("failed")},
          {"clips_per_hour", computed > 0 && result.seconds > 0 ? nlohmann::json(computed * 3600.0 / result.seconds)
                                                                : nlohmann::json(nullptr)},
          {"clips", clips}};
}

std::string summary_table(const BatchResult& result) {
  std::string table;
  char line[512];
  std::snprintf(line, sizeof line, "%-24s %-8s %8s %7s %8s %10s %9s  %s\n", "clip", "status", "seconds", "frames",
                "windows", "ATE", "size", "error / note");
  table += line;
  for (const ClipResult& c : result.clips) {
    const std::string ate = c.ate ? std::to_string(*c.ate).substr(0, 8) : "-";
    const std::string remark = c.status == "failed" ? c.error : c.note;
    std::snprintf(line, sizeof line, "%-24s %-8s %8.1f %7d %8d %10s %9s  %s\n", c.name.c_str(), c.status.c_str(), c.seconds,
                  c.figures.frames, c.figures.windows, ate.c_str(), byte_text(c.bytes).c_str(), remark.c_str());
    table += line;
  }
  std::snprintf(line, sizeof line, "%zu of %zu clips (shard %d/%d, %s): %d done, %d skipped, %d failed in %.1f s, %d jobs x %d threads",
                result.clips.size(), result.manifest_clips, result.shard.index, result.shard.count,
                result.shard.source.c_str(), result.count("done"), result.count("skipped"), result.count("failed"),
                result.seconds, result.jobs, result.threads_per_job);
  table += line;
  if (result.count("done") > 0 && result.seconds > 0) {
    std::snprintf(line, sizeof line, ", %.0f clips/hour", result.count("done") * 3600.0 / result.seconds);
    table += line;
  }
  return table + "\n";
}

}  // namespace lfg::batch
