#include "app/model_flags.h"

#include <spdlog/spdlog.h>

#include "app/commands.h"
#include "app/device_option.h"
#include "app/fusion_flags.h"
#include "app/number_checks.h"
#include "recon/bundled_model.h"
#include "recon/model/device.h"

namespace lfg::app {

void add_model_flags(CLI::App& cmd, ModelFlags& f, const ModelFlagSet& set) {
  cmd.add_option("--model", f.model, set.model_help);
  if (set.window) {
    cmd.add_option("--observed", f.observed, "Observed frames per window (N)")->capture_default_str()->check(positive_number());
    cmd.add_option("--future", f.future, "Future frames per window (M; default: the checkpoint's, 0 for pi3)")
        ->check(non_negative_number());
  }
  if (set.stride)
    cmd.add_option("--stride", f.stride, "Sampled frames between window starts (default N-1: one frame of overlap)")
        ->check(non_negative_number());
  if (set.size)
    cmd.add_option("--size", f.size,
                   "Network input size WxH, multiples of 14 (default: the checkpoint's training size, else the pi3 "
                   "rule / LFG 518x294)")
        ->capture_default_str();
  if (set.size && set.untrained_size) add_untrained_size_flag(cmd, f.untrained_size);
  cmd.add_option("--threads", f.threads, "CPU threads (0 = all cores)")->check(non_negative_number());
  cmd.add_flag("--bf16", f.bf16, "Run the transformer trunk in bfloat16 (heads stay float32)");
  add_device_option(cmd, f.device);
}

std::filesystem::path model_path(const ModelFlags& f) {
  return f.model.empty() ? bundled_model_path() : std::filesystem::path(f.model);
}

PredictOptions to_predict_options(const ModelFlags& f) {
  PredictOptions o;
  o.observed = f.observed;
  o.future = f.future;
  o.stride = f.stride;
  o.threads = f.threads;
  o.bf16 = f.bf16;
  o.untrained_size = f.untrained_size;
  o.device = resolve_device(f.device);
  if (!f.size.empty()) {
    const Size s = parse_size(f.size, "--size");
    o.size = {s.width, s.height};
  }
  return o;
}

Predictor load_predictor(const ModelFlags& f) {
  resolve_device(f.device);
  const std::filesystem::path path = model_path(f);
  Predictor predictor = Predictor::load(path);
  spdlog::info("{}: {}", path.string(), predictor.info().summary());
  return predictor;
}

}  // namespace lfg::app
