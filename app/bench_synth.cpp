// `lfg4d bench synth`: synthetic-world rendering speed, frames per second with the configured
// threads against a single thread measured in the same run (the output is identical either way).
#include <time.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "app/bench.h"
#include "app/commands.h"
#include "app/number_checks.h"
#include "recon/error.h"
#include "recon/synth/world.h"

namespace lfg::app {
namespace {

struct BenchSynthCommand {
  int frames = 60;
  std::string size = "518x294";
  int threads = 2;
  uint64_t seed = 0;
};

struct Timing {
  double wall = 0, cpu = 0;  // seconds; CPU time of the whole process, so a busy machine can be told apart
};

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Time to render the clip (the world's layout included, as `lfg4d synth` does).
Timing time_clip(const SynthOptions& options) {
  const double cpu0 = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  const SynthClip clip = render_synthetic_clip(options);
  Timing t{std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), process_cpu_seconds() - cpu0};
  if (clip.frames.size() != static_cast<size_t>(options.frames)) throw Error("bench synth: wrong frame count");
  return t;
}

void print_timing(const char* label, const Timing& t, int frames, const Timing* baseline) {
  std::printf("  %-10s %7.2f s wall  %7.1f frames/s  cpu %6.2f s (%5.1f ms/frame)", label, t.wall, frames / t.wall, t.cpu,
              1000 * t.cpu / frames);
  if (baseline) std::printf("  %.2fx the baseline (wall)\n", baseline->wall / t.wall);
  else std::printf("  (baseline)\n");
}

}  // namespace

void add_bench_synth(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("synth", "Synthetic world: frames per second, threads vs one thread");
  auto opt = std::make_shared<BenchSynthCommand>();
  cmd->add_option("--frames", opt->frames, "Frames per clip")->capture_default_str()->check(positive_number());
  cmd->add_option("--frame-size", opt->size, "Frame size WxH")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Threads of the measured run")->capture_default_str()->check(positive_number());
  cmd->add_option("--seed", opt->seed, "World seed")->capture_default_str();
  cmd->callback([opt] {
    const Size size = parse_size(opt->size, "--frame-size");
    SynthOptions options;
    options.seed = opt->seed;
    options.frames = opt->frames;
    options.width = size.width;
    options.height = size.height;
    std::printf("synth: %d frames at %dx%d, seed %llu, %u cores\n", options.frames, size.width, size.height,
                static_cast<unsigned long long>(options.seed), std::thread::hardware_concurrency());
    options.threads = 1;
    const Timing single = time_clip(options);
    print_timing("1 thread", single, options.frames, nullptr);
    options.threads = opt->threads;
    const Timing multi = time_clip(options);
    const std::string label = std::to_string(opt->threads) + " threads";
    print_timing(label.c_str(), multi, options.frames, &single);
  });
}

}  // namespace lfg::app
