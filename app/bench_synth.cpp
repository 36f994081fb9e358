// `lfg4d bench synth`: synthetic-world rendering speed, frames per second with the configured
// threads against a single thread measured in the same run (the output is identical either way).
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "app/bench.h"
#include "app/commands.h"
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

// Seconds to render the clip (the world's layout included, as `lfg4d synth` does).
double time_clip(const SynthOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const SynthClip clip = render_synthetic_clip(options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (clip.frames.size() != static_cast<size_t>(options.frames)) throw Error("bench synth: wrong frame count");
  return seconds;
}

}  // namespace

void add_bench_synth(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("synth", "Synthetic world: frames per second, threads vs one thread");
  auto opt = std::make_shared<BenchSynthCommand>();
  cmd->add_option("--frames", opt->frames, "Frames per clip")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--size", opt->size, "Frame size WxH")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Threads of the measured run")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->seed, "World seed")->capture_default_str();
  cmd->callback([opt] {
    const Size size = parse_size(opt->size);
    SynthOptions options;
    options.seed = opt->seed;
    options.frames = opt->frames;
    options.width = size.width;
    options.height = size.height;
    std::printf("synth: %d frames at %dx%d, seed %llu, %u cores\n", options.frames, size.width, size.height,
                static_cast<unsigned long long>(options.seed), std::thread::hardware_concurrency());
    options.threads = 1;
    const double single = time_clip(options);
    std::printf("  1 thread:  %7.2f s  %7.1f frames/s  (baseline)\n", single, options.frames / single);
    options.threads = opt->threads;
    const double multi = time_clip(options);
    std::printf("  %d threads: %7.2f s  %7.1f frames/s  %.2fx the baseline\n", opt->threads, multi, options.frames / multi,
                single / multi);
  });
}

}  // namespace lfg::app
