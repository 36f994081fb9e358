// `lfg4d bench model`: network speed against a plain sgemm measured in the same run. Small models
// report frames per second; --full runs the full-size pi3 (random weights in the real layout,
// written to a temporary checkpoint and loaded through the normal path) on one window of 3 frames at
// 294x518: seconds per window, achieved GFLOP/s vs sgemm, peak resident memory.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>

#include "app/bench.h"
#include "app/commands.h"
#include "app/model_flags.h"
#include "recon/model/device.h"
#include "recon/model/predictor.h"
#include "recon/model/random_weights.h"
#include "recon/model/runtime_info.h"

namespace lfg::app {
namespace {

namespace fs = std::filesystem;

struct BenchModelCommand {
  bool full = false;
  int repeats = 3;
  ModelFlags model;  // --model: an existing checkpoint instead of random weights
  BenchModelCommand() { model.size = "518x294"; }
};

double peak_rss_gb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0 / 1024.0;  // ru_maxrss is in kB on Linux
}

std::vector<cv::Mat> random_frames(int count, Size size) {
  std::vector<cv::Mat> frames;
  cv::RNG rng(1);
  for (int i = 0; i < count; ++i) {
    cv::Mat f(size.height, size.width, CV_8UC3);
    rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    frames.push_back(f);
  }
  return frames;
}

// A small LFG-shaped model (dims 64, a block or two per stage) for frames-per-second figures.
ModelConfig small_lfg() {
  ModelConfig c;
  c.encoder = {64, 2, 4, 256};
  c.decoder = {64, 4, 4, 256};
  c.head_decoder = {64, 1, 4, 256};
  c.point_out = 64;
  c.camera_out = 32;
  c.ar = {128, 2, 4, 192};
  c.ar_spatial_rows = 4096;
  c.future_frames = 3;
  c.segmentation_classes = 7;
  c.motion_channels = 1;
  return c;
}

// Loads a checkpoint and times whole windows; `repeats` timed runs after a warm-up one (with
// repeats == 1 the single run is timed cold: a full-size forward takes minutes on a laptop CPU).
void bench_checkpoint(const std::string& label, const fs::path& path, const BenchModelCommand& opt, Device device,
                      int repeats) {
  const auto t_load = std::chrono::steady_clock::now();
  Predictor predictor = Predictor::load(path);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
  const ModelConfig& c = predictor.info().config;
  PredictOptions options = to_predict_options(opt.model);
  options.untrained_size = true;  // speed does not depend on what the weights learned
  const Size size{options.size.width, options.size.height};
  const int observed = options.observed, m = predictor.future_frames(options);
  const auto frames = random_frames(observed, size);
  // The baseline runs with the BLAS threads this network's windows get (runtime_info.h).
  fit_blas_threads_to_network(c.decoder.dim);
  const double sgemm = measure_sgemm_gflops(1024, device);
  if (repeats > 1) predictor.predict_window(frames, options);  // warm-up (first touch of weights, allocator)
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    predictor.predict_window(frames, options);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double gflop = 2 * estimate_forward_macs(c, observed, m, size.width, size.height, options.kv_cache) / 1e9;
  std::printf("%s: %s\n", label.c_str(), c.summary().c_str());
  std::printf("  baseline: sgemm 1024^3 %.1f GFLOP/s on the %s (%d BLAS threads)\n", sgemm, device_name(device),
              std::max(1, openblas_threads()));
  std::printf("  window %d observed + %d future at %dx%d%s: %.3f s per window (best of %d), %.3f observed frames/s, load %.1f s\n",
              observed, m, size.width, size.height, options.bf16_trunk() ? " (bf16 trunk)" : "", best, repeats,
              observed / best, load_s);
  std::printf("  %.1f GFLOP per window (%.1f per observed frame): %.1f GFLOP/s = %.0f%% of sgemm\n", gflop,
              gflop / observed, gflop / best, 100 * gflop / best / sgemm);
  std::printf("  peak resident memory so far: %.2f GB\n", peak_rss_gb());
}

void run_bench_model(const BenchModelCommand& opt) {
  const Device device = resolve_device(opt.model.device);
  configure_torch_cpu(opt.model.threads);
  const TorchRuntimeInfo rt = torch_runtime_info();
  std::printf("LibTorch %s, %d threads, BLAS %s, device %s\n", rt.torch_version.c_str(), rt.intra_op_threads,
              loaded_blas().c_str(), device_name(device));

  const fs::path dir = fs::temp_directory_path() / ("lfg4d-bench-model-" + std::to_string(getpid()));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};

  if (!opt.model.model.empty()) {
    bench_checkpoint(opt.model.model, opt.model.model, opt, device, opt.repeats);
    return;
  }
  write_random_weights(dir / "small.safetensors", small_lfg());
  bench_checkpoint("small LFG (random weights)", dir / "small.safetensors", opt, device, opt.repeats);
  if (opt.full) {
    const auto t0 = std::chrono::steady_clock::now();
    write_random_weights(dir / "pi3.safetensors", ModelConfig::pi3_full());
    std::printf("wrote full-size pi3 random weights (%.2f GB) in %.1f s\n", fs::file_size(dir / "pi3.safetensors") / 1e9,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    bench_checkpoint("full pi3 (random weights in the real layout)", dir / "pi3.safetensors", opt, device, 1);
  }
}

}  // namespace

void add_bench_model(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("model", "Network speed vs a same-run sgemm (small model; --full: full-size pi3)");
  auto opt = std::make_shared<BenchModelCommand>();
  cmd->add_flag("--full", opt->full, "Also run the full-size pi3 (writes ~3.8 GB of random weights to the temp folder; minutes)");
  ModelFlagSet model_flags;
  model_flags.stride = false;          // one window
  model_flags.untrained_size = false;  // any size: speed does not depend on what the weights learned
  model_flags.model_help = "Benchmark this checkpoint instead of random weights";
  add_model_flags(*cmd, opt->model, model_flags);
  cmd->add_option("--repeats", opt->repeats, "Timed runs of the small model (best is reported)")->capture_default_str();
  cmd->callback([opt] { run_bench_model(*opt); });
}

}  // namespace lfg::app
