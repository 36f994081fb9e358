#pragma once
// The options of every command that runs the network (predict, run, batch, view, validate, bench
// model), declared once: which weights, the window (N observed, M future, stride), the input size,
// threads, bf16 and the device. A command embeds a ModelFlags, adds the flags it takes, and turns them
// into the predictor's options here, so a flag means the same thing in every command.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "recon/model/predictor.h"

namespace lfg::app {

struct ModelFlags {
  std::string model;  // empty: the bundled model
  int observed = 3, future = -1, stride = 0, threads = 0;
  std::string size;   // WxH; empty: the checkpoint's training size, else the kind's rule
  bool bf16 = false, untrained_size = false;
  std::string device = "auto";  // app/device_option.h
};

// Which of the flags a command takes: all of them unless it runs one window per clip (no --stride),
// uses --size for something else (the viewer's window), runs any size (a benchmark), or sets the
// window itself (teach: the teacher sees the student's N + M frames, no --observed / --future).
struct ModelFlagSet {
  bool window = true, stride = true, size = true, untrained_size = true;
  const char* model_help = "Weights (.safetensors: pi3, LFG, or trained by lfg4d train; default: the bundled model)";
};

void add_model_flags(CLI::App& cmd, ModelFlags& flags, const ModelFlagSet& set = {});

// --model, or the bundled model.
std::filesystem::path model_path(const ModelFlags& flags);
// The predictor's options; resolves --device, so a CUDA request on a CPU build throws here.
PredictOptions to_predict_options(const ModelFlags& flags);
// The weights, loaded after the device is resolved (so a bad --device fails before any clip is read);
// logs the model's one-line summary.
Predictor load_predictor(const ModelFlags& flags);

}  // namespace lfg::app
