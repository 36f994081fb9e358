#include "recon/batch/batch_run.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "recon/atomic_file.h"
#include "recon/batch/output_layout.h"
#include "recon/disk_usage.h"
#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "recon/metrics/clip_trajectory.h"
#include "recon/metrics/scene_eval.h"
#include "recon/thread_count.h"

namespace lfg::batch {
namespace fs = std::filesystem;

namespace {

constexpr const char* kRecordFormat = "lfg4d-batch-clip";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The record of a finished clip folder, or null when absent or unreadable.
nlohmann::json read_record(const fs::path& dir) {
  const auto record = nlohmann::json::parse(read_text(dir / kClipRecordName), nullptr, false);
  if (!record.is_object() || record.value("format", "") != kRecordFormat || !record.contains("fingerprint") ||
      !record["fingerprint"].is_string())
    return nullptr;
  return record;
}

bool records(const fs::path& dir, const std::string& fingerprint) {
  const nlohmann::json record = read_record(dir);
  return record.is_object() && record["fingerprint"] == fingerprint;
}

nlohmann::json record_json(const ClipResult& r, const std::string& fingerprint) {
  return {{"format", kRecordFormat},     {"version", 1},
          {"fingerprint", fingerprint},  {"source", r.source},
          {"ground_truth", r.ground_truth}, {"frames", r.figures.frames},
          {"windows", r.figures.windows}, {"seconds", r.seconds},
          {"ate", r.ate ? nlohmann::json(*r.ate) : nlohmann::json(nullptr)}, {"note", r.note}};
}

// A skipped clip reports what its record says.
void fill_from_record(ClipResult& r, const nlohmann::json& record) {
  auto integer = [&](const char* key) { return record.contains(key) && record[key].is_number_integer() ? record[key].get<int>() : 0; };
  r.figures.frames = integer("frames");
  r.figures.windows = integer("windows");
  if (record.contains("ate") && record["ate"].is_number()) r.ate = record["ate"].get<double>();
  if (record.contains("note") && record["note"].is_string()) r.note = record["note"].get<std::string>();
}

// What may stand where a clip's result goes: nothing, or a folder an earlier batch finished. Anything
// else (the user's folder, a link, a file) is not the batch's to replace.
void check_replaceable(const fs::path& final_dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(final_dir, ec)) || is_batch_clip_folder(final_dir)) return;
  throw file_error(final_dir.string(), "is in the way and is no clip folder of a batch (no " + std::string(kClipRecordName) +
                                           "); move it away");
}

// A partial folder the batch can reuse or clear: absent, empty, or marked by the batch.
void check_partial(const fs::path& partial) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(partial, ec))) return;
  if (!fs::is_symlink(partial, ec) && fs::is_directory(partial, ec) &&
      (fs::is_empty(partial, ec) || fs::is_regular_file(partial / kPartialMarkName, ec)))
    return;
  throw file_error(partial.string(), "is in the way and was not written by a batch (no " + std::string(kPartialMarkName) +
                                         "); move it away");
}

// Moves a complete partial folder to its final place; an older result there is replaced. The old
// one waits under a name no clip can have ('~' never appears in one) until the new one is in place.
void promote(const fs::path& partial, const fs::path& final_dir) {
  check_replaceable(final_dir);
  if (fs::exists(final_dir)) {
    const fs::path old = partial.string() + "~replaced";
    fs::remove_all(old);
    fs::rename(final_dir, old);
    fs::rename(partial, final_dir);
    fs::remove_all(old);
  } else {
    fs::rename(partial, final_dir);
  }
  fs::remove(final_dir / kPartialMarkName);
}

class LogFile {
 public:
  explicit LogFile(const fs::path& path) : file_(std::fopen(path.string().c_str(), "a")) {
    if (!file_) throw file_error(path.string(), "cannot be opened for writing");
  }
  ~LogFile() { std::fclose(file_); }
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;
  std::FILE* get() const { return file_; }

 private:
  std::FILE* file_;
};

// One clip: skipped when done, else computed in OUT/.partial/NAME and promoted.
ClipResult process_clip(const ClipEntry& clip, const Fingerprinter& fingerprint, const ClipRunner& runner,
                        const fs::path& out, int threads) {
  ClipResult r;
  r.name = clip.name;
  r.source = clip.source.string();
  r.ground_truth = clip.ground_truth.string();
  const auto start = std::chrono::steady_clock::now();
  const fs::path final_dir = out / clip.name, partial = out / kPartialFolderName / clip.name;
  try {
    check_replaceable(final_dir);  // before the clip is computed, not after
    check_partial(partial);
    const std::string expected = fingerprint(clip);
    if (const nlohmann::json record = read_record(final_dir); record.is_object() && record["fingerprint"] == expected) {
      r.status = "skipped";
      fill_from_record(r, record);
      r.bytes = disk_bytes(final_dir);
      return r;
    }
    if (records(partial, expected)) {  // finished, but killed before it was moved into place
      promote(partial, final_dir);
      r.status = "skipped";
      fill_from_record(r, read_record(final_dir));
      r.bytes = disk_bytes(final_dir);
      return r;
    }
    // A partial folder of other inputs or options holds nothing this run may reuse.
    if (fs::exists(partial) && read_text(partial / kPartialMarkName) != expected) fs::remove_all(partial);
    ensure_writable_dir(partial);
    write_file_atomic(partial / kPartialMarkName, expected);
    {
      const LogFile log(partial / "run.log");
      try {
        r.figures = runner(clip, partial, threads, log.get());
      } catch (const std::exception& e) {
        std::fprintf(log.get(), "failed: %s\n", e.what());
        throw;
      }
    }
    if (!clip.ground_truth.empty()) {
      try {
        r.ate = scene_ate(partial, clip.ground_truth);
      } catch (const Error& e) {
        r.note = std::string("no ATE: ") + e.what();
      }
    }
    r.seconds = seconds_since(start);
    write_file_atomic(partial / kClipRecordName, record_json(r, expected).dump(1) + "\n");
    promote(partial, final_dir);
    r.status = "done";
    r.bytes = disk_bytes(final_dir);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.error = e.what();
    r.seconds = seconds_since(start);
  }
  return r;
}

}  // namespace

int BatchResult::count(const std::string& status) const {
  return static_cast<int>(std::count_if(clips.begin(), clips.end(), [&](const ClipResult& c) { return c.status == status; }));
}

double scene_ate(const fs::path& scene_dir, const fs::path& ground_truth) {
  const Scene4D scene = fusion::load_scene(scene_dir);
  const metrics::SceneEvalReport report = metrics::evaluate_whole_clip(
      metrics::scene_trajectory(scene), metrics::load_ground_truth(ground_truth), scene_dir.string(), "scene", nullptr);
  if (!report.prediction.trajectory.valid) throw Error(scene_dir.string() + ": the trajectory could not be scored");
  return report.prediction.trajectory.ate;
}

fs::path summary_path(const fs::path& out, const Shard& shard) {
  if (shard.count == 1) return out / "batch_summary.json";
  return out / ("batch_summary.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json");
}

BatchResult run_batch(const std::vector<ClipEntry>& clips, const std::vector<size_t>& positions, const Shard& shard,
                      const Fingerprinter& fingerprint, const RunnerFactory& make_runner, const BatchOptions& options) {
  ensure_writable_dir(options.out);
  BatchResult result;
  result.shard = shard;
  result.manifest_clips = clips.size();
  result.jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<size_t>(1, positions.size()))));
  result.threads_per_job = std::max(1, usable_threads(options.threads) / result.jobs);
  result.clips.resize(positions.size());
  const auto start = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex log_mutex, load_mutex;
  auto work = [&](int job) {
    ClipRunner runner;  // made on first use: a job whose clips are all done loads nothing
    for (size_t i = next++; i < positions.size(); i = next++) {
      const ClipEntry& clip = clips[positions[i]];
      const ClipRunner lazy = [&](const ClipEntry& c, const fs::path& dir, int threads, std::FILE* log) {
        if (!runner) {
          const std::lock_guard<std::mutex> lock(load_mutex);  // weights load one job at a time
          runner = make_runner(job);
        }
        return runner(c, dir, threads, log);
      };
      result.clips[i] = process_clip(clip, fingerprint, lazy, options.out, result.threads_per_job);
      const ClipResult& r = result.clips[i];
      const std::lock_guard<std::mutex> lock(log_mutex);
      const int n = ++finished;
      if (r.status == "failed") spdlog::error("[{}/{}] {}: failed: {}", n, positions.size(), r.name, r.error);
      else spdlog::info("[{}/{}] {}: {} ({:.1f} s)", n, positions.size(), r.name, r.status, r.seconds);
    }
  };
  std::vector<std::thread> threads;
  for (int job = 1; job < result.jobs; ++job) threads.emplace_back(work, job);
  work(0);
  for (auto& t : threads) t.join();
  result.seconds = seconds_since(start);
  std::error_code ec;
  fs::remove(options.out / kPartialFolderName, ec);  // only when empty: nothing left to resume
  return result;
}

}  // namespace lfg::batch
