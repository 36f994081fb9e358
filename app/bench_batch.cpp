// `lfg4d bench batch MANIFEST --jobs K`: batch throughput, clips per hour with K clips at once against
// one at a time, both measured in this run on the same clips (each into a fresh scratch folder, removed
// afterwards), the machine's threads divided between the jobs. One at a time runs before and after the
// K-job run and the faster of the two is the baseline, so warm-up and a change of load in the meantime
// do not flatter the K jobs.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "app/batch_jobs.h"
#include "app/bench.h"
#include "app/number_checks.h"
#include "recon/batch/manifest.h"
#include "recon/error.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

struct BenchBatchCommand {
  std::string manifest, work;
  int jobs = 2;
  RunOptions run;
};

// Clips per hour of one batch of every clip into a fresh `dir`.
double clips_per_hour(const std::vector<batch::ClipEntry>& clips, int jobs, const BenchBatchCommand& c,
                      const batch::Fingerprinter& fingerprint, const fs::path& dir) {
  fs::remove_all(dir);
  batch::BatchOptions options;
  options.out = dir;
  options.jobs = jobs;
  options.threads = c.run.model.threads;
  const batch::BatchResult r = batch::run_batch(clips, batch::shard_positions(clips.size(), {}), {}, fingerprint,
                                                run_clip_factory(c.run, fingerprint), options);
  if (r.count("done") != static_cast<int>(clips.size()))
    throw Error("bench batch: " + std::to_string(r.count("failed")) + " clips failed (run lfg4d batch to see why)");
  const double rate = clips.size() * 3600.0 / r.seconds;
  std::printf("  %d job%s x %d threads: %7.1f s  %8.1f clips/hour", r.jobs, r.jobs == 1 ? " " : "s", r.threads_per_job,
              r.seconds, rate);
  fs::remove_all(dir);
  return rate;
}

}  // namespace

void add_bench_batch(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("batch", "Batch throughput: clips per hour, --jobs K clips at once vs one at a time");
  auto c = std::make_shared<BenchBatchCommand>();
  cmd->add_option("manifest", c->manifest, "Clips, as for lfg4d batch")->required()->check(CLI::ExistingPath);
  cmd->add_option("--jobs", c->jobs, "Clips at once in the measured run")->capture_default_str()->check(positive_number());
  cmd->add_option("--work", c->work, "Scratch folder for the outputs (default: the system's temporary folder)");
  add_run_options(*cmd, c->run);
  cmd->callback([c, cmd] {
    const std::vector<batch::ClipEntry> clips = batch::read_manifest(c->manifest);
    const fs::path work = c->work.empty() ? fs::temp_directory_path() / ("lfg4d-bench-batch-" + std::to_string(getpid()))
                                          : fs::path(c->work);
    const batch::Fingerprinter fingerprint = run_fingerprinter(c->run, *cmd);
    std::printf("batch: %zu clips of %s, %u cores\n", clips.size(), c->manifest.c_str(), std::thread::hardware_concurrency());
    const double before = clips_per_hour(clips, 1, *c, fingerprint, work / "jobs-1");
    std::printf("  (baseline, before)\n");
    const double many = clips_per_hour(clips, c->jobs, *c, fingerprint, work / ("jobs-" + std::to_string(c->jobs)));
    std::printf("\n");
    const double after = clips_per_hour(clips, 1, *c, fingerprint, work / "jobs-1");
    std::printf("  (baseline, after)\n");
    std::printf("%d jobs: %.2fx the faster baseline\n", c->jobs, many / std::max(before, after));
    std::error_code ec;
    fs::remove(work, ec);
  });
}

}  // namespace lfg::app
