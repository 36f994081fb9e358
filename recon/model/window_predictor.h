#pragma once
// What the rest of the app needs of a network that predicts a clip in windows: the pipeline
// (pipeline/pipeline.h), validation and the viewer see the model only through this interface, so the
// libraries above recon/model link no LibTorch. lfg::Predictor (recon/model/predictor.h) implements it;
// tests may pass their own. Header only: including it adds no link dependency.
#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "recon/clip.h"
#include "recon/model/device.h"
#include "recon/network_view.h"
#include "recon/prediction.h"

namespace lfg {

struct PredictOptions {
  int observed = 3;        // N observed frames per window
  int stride = 0;          // sampled frames between window starts; 0 = N-1 (one frame of overlap)
  int future = -1;         // M future frames per window; -1 = the checkpoint's default (pi3: 0)
  InputSize size;          // network input; 0x0 = the checkpoint's rule (pi3 rule / LFG 518x294)
  // A checkpoint `lfg4d train` made records the one size it was trained at; another explicit size
  // is refused (a small network collapses on inputs it has never seen) unless this is set.
  bool untrained_size = false;
  AspectMode aspect = AspectMode::Crop;  // a fixed-size input of another aspect than the frames' (NetworkView)
  int threads = 0;         // LibTorch intra-op threads; 0 = all cores
  bool bf16 = false;       // transformer trunk in bfloat16 (heads stay float32)
  bool kv_cache = true;    // AR rollout with a key/value cache (same result, fewer frame passes)
  Device device = Device::Cpu;  // weights and activations there; outputs come back to the CPU
  std::filesystem::path cache_dir;  // per-window results, reused when weights and options match

  bool bf16_trunk() const { return bf16 || device == Device::Cuda; }  // CUDA always runs the trunk in bf16
};

struct PredictStats {
  int windows = 0, computed = 0, reused = 0;
  bool cancelled = false;
  double seconds = 0;  // spent computing (not loading cached windows)
};

// Called after each window with (windows done, windows total).
using PredictProgress = std::function<void(int done, int total)>;
// The prediction so far (every finished window's frames), after each window: for showing a clip while
// it is still being predicted.
using PredictedSoFar = std::function<void(const Prediction& so_far)>;

class WindowPredictor {
 public:
  virtual ~WindowPredictor() = default;
  // The input size frames of width x height get under `options` (throws lfg::Error for a size the
  // checkpoint refuses).
  virtual InputSize input_size(int width, int height, const PredictOptions& options) const = 0;
  // How frames of width x height become the network input (crop, pad or the whole frame).
  virtual NetworkView network_view(int width, int height, const PredictOptions& options) const = 0;
  // M for `options` (0 for a checkpoint that predicts no future).
  virtual int future_frames(const PredictOptions& options) const = 0;
  // One window of equal-size RGB frames -> its N + M frames (see Predictor::predict_window).
  virtual std::vector<PredictedFrame> predict_window(const std::vector<cv::Mat>& frames, const PredictOptions& options) = 0;
  // A whole clip in overlapping windows (see Predictor::predict).
  virtual Prediction predict(const Clip& clip, const PredictOptions& options, const PredictProgress& progress = {},
                             std::atomic<bool>* cancel = nullptr, PredictStats* stats = nullptr,
                             const PredictedSoFar& on_window = {}) = 0;
};

}  // namespace lfg
