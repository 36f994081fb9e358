// recon/batch/batch_run.h with a stand-in runner (no model): skipping what is done, carrying on past a
// failure, resuming after a crash, recomputing when the fingerprint changes, K jobs at once.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "recon/batch/batch_run.h"
#include "recon/batch/batch_summary.h"
#include "recon/error.h"
#include "tests/common/test_support.h"

using namespace lfg;
using namespace lfg::batch;
namespace fs = std::filesystem;

namespace {

std::vector<ClipEntry> clips(int n) {
  std::vector<ClipEntry> out;
  for (int i = 0; i < n; ++i) out.push_back({fs::path("clip" + std::to_string(i) + ".mp4"), "c" + std::to_string(i), {}});
  return out;
}

std::vector<size_t> all(size_t n) { return shard_positions(n, {}); }

// Counts the clips it computes and how many run at once; writes a result file; throws for the clips
// named in `fail`.
struct FakeRunner {
  std::mutex mutex;
  std::vector<std::string> computed;
  std::set<std::string> fail;
  std::atomic<int> running{0}, most_running{0};
  std::vector<int> threads_seen;
  int company = 1;  // clips each run waits (up to 5 s) to see running at once, so overlap does not hang on timing

  RunnerFactory factory() {
    return [this](int) -> ClipRunner {
      return [this](const ClipEntry& clip, const fs::path& out, int threads, std::FILE* log) {
        const int now = ++running;
        for (int seen = most_running; now > seen && !most_running.compare_exchange_weak(seen, now);) {
        }
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (most_running < company && std::chrono::steady_clock::now() < give_up)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        --running;
        {
          const std::lock_guard<std::mutex> lock(mutex);
          computed.push_back(clip.name);
          threads_seen.push_back(threads);
        }
        std::fprintf(log, "ran %s\n", clip.name.c_str());
        if (fail.count(clip.name)) throw Error(clip.source.string() + ": cannot be decoded");
        std::ofstream(out / "result.txt") << clip.name;
        return ClipFigures{10, 4};
      };
    };
  }
};

Fingerprinter fixed(const std::string& print) {
  return [print](const ClipEntry& c) { return print + ":" + c.name; };
}

BatchOptions options(const fs::path& out, int jobs = 1) {
  BatchOptions o;
  o.out = out;
  o.jobs = jobs;
  o.threads = 4;
  return o;
}

}  // namespace

TEST(BatchRun, DoneClipsAreSkippedAndNothingIsRecomputed) {
  const fs::path out = test::scratch_dir("batch_skip");
  FakeRunner runner;
  const BatchResult first = run_batch(clips(3), all(3), {}, fixed("a"), runner.factory(), options(out));
  EXPECT_EQ(first.count("done"), 3);
  EXPECT_EQ(runner.computed.size(), 3u);
  for (const char* name : {"c0", "c1", "c2"}) {
    EXPECT_TRUE(fs::exists(out / name / "result.txt")) << name;
    EXPECT_TRUE(fs::exists(out / name / "batch_clip.json")) << name;
    EXPECT_TRUE(fs::exists(out / name / "run.log")) << name;
  }
  EXPECT_FALSE(fs::exists(out / ".partial"));  // nothing left to resume
  const BatchResult second = run_batch(clips(3), all(3), {}, fixed("a"), runner.factory(), options(out));
  EXPECT_EQ(second.count("skipped"), 3);
  EXPECT_EQ(runner.computed.size(), 3u);
  EXPECT_EQ(second.clips[1].figures.frames, 10);  // from the record
  EXPECT_EQ(second.clips[1].figures.windows, 4);
}

TEST(BatchRun, AChangedFingerprintRecomputesAndReplaces) {
  const fs::path out = test::scratch_dir("batch_refingerprint");
  FakeRunner runner;
  run_batch(clips(2), all(2), {}, fixed("a"), runner.factory(), options(out));
  std::ofstream(out / "c0" / "stale.txt") << "from the first options";
  const BatchResult again = run_batch(clips(2), all(2), {}, fixed("b"), runner.factory(), options(out));
  EXPECT_EQ(again.count("done"), 2);
  EXPECT_EQ(runner.computed.size(), 4u);
  EXPECT_FALSE(fs::exists(out / "c0" / "stale.txt"));  // the old folder was replaced as a whole
  EXPECT_TRUE(fs::exists(out / "c0" / "result.txt"));
}

TEST(BatchRun, AFailingClipIsReportedAndTheRestCarryOn) {
  const fs::path out = test::scratch_dir("batch_failure");
  FakeRunner runner;
  runner.fail = {"c1"};
  const BatchResult r = run_batch(clips(3), all(3), {}, fixed("a"), runner.factory(), options(out));
  EXPECT_EQ(r.count("done"), 2);
  ASSERT_EQ(r.clips[1].status, "failed");
  EXPECT_EQ(r.clips[1].error, "clip1.mp4: cannot be decoded");
  EXPECT_FALSE(fs::exists(out / "c1"));                          // never where a result is expected
  EXPECT_TRUE(fs::exists(out / ".partial" / "c1" / "run.log"));  // kept, to resume and to read
  const nlohmann::json summary = summary_json(r);
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_EQ(summary["clips"][1]["error"], "clip1.mp4: cannot be decoded");
  EXPECT_NE(summary_table(r).find("failed    "), std::string::npos);
  runner.fail.clear();
  const BatchResult retry = run_batch(clips(3), all(3), {}, fixed("a"), runner.factory(), options(out));
  EXPECT_EQ(retry.count("skipped"), 2);
  EXPECT_EQ(retry.clips[1].status, "done");
  EXPECT_EQ(runner.computed, (std::vector<std::string>{"c0", "c1", "c2", "c1"}));
}

// A process killed inside a clip leaves OUT/.partial/NAME: the rerun computes that clip in the same
// folder (so the model's per-window cache there is reused) and skips the finished ones.
TEST(BatchRun, ACrashedClipResumesInItsPartialFolder) {
  const fs::path out = test::scratch_dir("batch_crash");
  FakeRunner runner;
  run_batch(clips(2), all(2), {}, fixed("a"), runner.factory(), options(out));
  fs::create_directories(out / ".partial" / "c2" / "prediction.cache");
  std::ofstream(out / ".partial" / "c2" / "batch_fingerprint.txt") << "a:c2";
  std::ofstream(out / ".partial" / "c2" / "prediction.cache" / "window_00000.npz") << "a finished window";
  std::set<std::string> cache_seen;
  const RunnerFactory checking = [&](int) -> ClipRunner {
    return [&](const ClipEntry& clip, const fs::path& dir, int, std::FILE*) {
      if (fs::exists(dir / "prediction.cache" / "window_00000.npz")) cache_seen.insert(clip.name);
      runner.computed.push_back(clip.name);
      return ClipFigures{3, 1};
    };
  };
  const BatchResult r = run_batch(clips(3), all(3), {}, fixed("a"), checking, options(out));
  EXPECT_EQ(r.count("skipped"), 2);
  EXPECT_EQ(r.clips[2].status, "done");
  EXPECT_EQ(cache_seen, std::set<std::string>{"c2"});
  // A partial folder of other options is cleared first.
  fs::create_directories(out / ".partial" / "c3" / "prediction.cache");
  std::ofstream(out / ".partial" / "c3" / "batch_fingerprint.txt") << "other options";
  std::ofstream(out / ".partial" / "c3" / "prediction.cache" / "window_00000.npz") << "stale";
  run_batch(clips(4), all(4), {}, fixed("a"), checking, options(out));
  EXPECT_EQ(cache_seen, std::set<std::string>{"c2"});
}

TEST(BatchRun, JobsRunClipsAtOnceWithTheThreadsDivided) {
  const fs::path out = test::scratch_dir("batch_jobs");
  FakeRunner runner;
  runner.company = 2;
  const BatchResult r = run_batch(clips(6), all(6), {}, fixed("a"), runner.factory(), options(out, 2));
  EXPECT_EQ(r.count("done"), 6);
  EXPECT_EQ(r.jobs, 2);
  EXPECT_EQ(runner.most_running, 2);
  EXPECT_EQ(r.threads_per_job, std::max(1, std::min(4, static_cast<int>(std::thread::hardware_concurrency())) / 2));
  EXPECT_EQ(std::set<int>(runner.threads_seen.begin(), runner.threads_seen.end()), std::set<int>{r.threads_per_job});
  for (size_t i = 0; i < r.clips.size(); ++i) EXPECT_EQ(r.clips[i].name, "c" + std::to_string(i));  // manifest order
}

TEST(BatchRun, SummaryJsonHoldsEveryClip) {
  const fs::path out = test::scratch_dir("batch_summary");
  FakeRunner runner;
  const BatchResult r = run_batch(clips(4), shard_positions(4, parse_shard("1/2")), parse_shard("1/2"), fixed("a"),
                                  runner.factory(), options(out));
  const nlohmann::json j = nlohmann::json::parse(summary_json(r).dump());
  EXPECT_EQ(j["format"], "lfg4d-batch-summary");
  EXPECT_EQ(j["manifest_clips"], 4);
  EXPECT_EQ(j["shard"]["index"], 1);
  EXPECT_EQ(j["shard"]["count"], 2);
  ASSERT_EQ(j["clips"].size(), 2u);
  EXPECT_EQ(j["clips"][0]["name"], "c1");
  EXPECT_EQ(j["clips"][1]["name"], "c3");
  EXPECT_EQ(j["clips"][0]["frames"], 10);
  EXPECT_TRUE(j["clips"][0]["ate"].is_null());  // no ground truth beside the clip
  EXPECT_EQ(summary_path(out, r.shard), out / "batch_summary.shard-1-of-2.json");
  EXPECT_EQ(summary_path(out, {}), out / "batch_summary.json");
}

// Issue 32: a clip's result folder replaced whatever stood at OUT/NAME (the clip itself, a link to
// it). Only a folder a batch finished is replaced, and only a partial folder a batch marked is cleared.
TEST(BatchRun, NothingTheBatchDidNotWriteIsReplacedOrCleared) {
  const fs::path dir = test::scratch_dir("batch_not_ours"), out = dir / "out";
  fs::create_directories(out / "c0");
  std::ofstream(out / "c0" / "clip.mp4") << "the user's video";
  fs::create_directories(dir / "elsewhere");
  std::ofstream(dir / "elsewhere" / "gt.npz") << "the user's truth";
  fs::create_directory_symlink(dir / "elsewhere", out / "c1");
  fs::create_directories(out / ".partial" / "c2");
  std::ofstream(out / ".partial" / "c2" / "notes.txt") << "the user's notes";
  FakeRunner runner;
  const BatchResult r = run_batch(clips(4), all(4), {}, fixed("a"), runner.factory(), options(out));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.clips[i].status, "failed") << i;
    EXPECT_NE(r.clips[i].error.find("is in the way"), std::string::npos) << r.clips[i].error;
  }
  EXPECT_EQ(r.clips[3].status, "done");
  EXPECT_EQ(runner.computed, std::vector<std::string>{"c3"}) << "a clip in the way is not computed first";
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(out / "c0" / "clip.mp4"), "the user's video");
  EXPECT_TRUE(fs::is_symlink(out / "c1"));
  EXPECT_EQ(text(dir / "elsewhere" / "gt.npz"), "the user's truth");
  EXPECT_EQ(fs::directory_iterator(dir / "elsewhere")->path().filename(), "gt.npz");
  EXPECT_EQ(text(out / ".partial" / "c2" / "notes.txt"), "the user's notes");
}
