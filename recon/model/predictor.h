#pragma once
// Torch-free inference API for the rest of the app (the pipeline, `lfg4d predict`, `run`, the viewer's
// background inference): load a pi3 / LFG checkpoint, run it over a clip in overlapping windows, get an
// lfg::Prediction. LibTorch stays inside recon/model/*.cpp. The pipeline sees it as a WindowPredictor
// (recon/model/window_predictor.h), so libraries above it need not link LibTorch.
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "recon/clip.h"
#include "recon/model/device.h"
#include "recon/model/model_config.h"
#include "recon/model/preprocess.h"
#include "recon/npz.h"
#include "recon/prediction.h"
#include "recon/model/window_predictor.h"

namespace lfg {

struct ModelInfo {
  std::string path;
  std::string fingerprint;  // SafetensorsFile::fingerprint(): keys caches of results
  ModelConfig config;
  std::string summary() const { return config.summary(); }
};

class Predictor final : public WindowPredictor {
 public:
  // Reads the architecture and all weights strictly; throws lfg::Error naming the file.
  static Predictor load(const std::filesystem::path& path);
  Predictor(Predictor&&) noexcept;
  Predictor& operator=(Predictor&&) noexcept;
  ~Predictor();

  const ModelInfo& info() const;
  // The size frames of width x height are resized to under `options`. Throws lfg::Error for an
  // explicit size that is not a multiple of the patch size, or (naming the checkpoint) not the
  // size it was trained at without options.untrained_size.
  InputSize input_size(int width, int height, const PredictOptions& options) const override;
  // How frames of width x height become the network input: pi3's size rule keeps their aspect
  // (the whole frame, resized); a fixed size (the checkpoint's, LFG's 518x294 or options.size) of
  // another aspect takes a centre crop or a padded frame, by options.aspect.
  NetworkView network_view(int width, int height, const PredictOptions& options) const override;
  // M for `options`; a pi3 checkpoint gives 0 (and logs that it cannot predict future frames).
  int future_frames(const PredictOptions& options) const override;

  // One window: RGB frames (any size, all equal) -> N + M frames with maps, poses, intrinsics and
  // images filled (a future frame gets the last observed image, its nearest colour source);
  // window / frame_index / time / predicted_from are left to the caller, is_future is set. Pixels
  // of a padded view that show no scene (NetworkView::is_padding) get confidence 0.
  std::vector<PredictedFrame> predict_window(const std::vector<cv::Mat>& frames, const PredictOptions& options) override;

  // A whole clip in windows (see plan_windows). Future frame j of a window predicts the source frame
  // on grid tick (last observed tick + j), with that frame's index and time (Clip::frame_of_tick),
  // so it shares frame_index and time with the later observation of the same tick;
  // predicted_from = the window's last observed frame. The options JSON records the sampling
  // (fps, hz), the network_view and, when the clip knows its intrinsics, them in network pixels.
  // With options.cache_dir set, finished windows are stored there and reused on a rerun with the
  // same weights and options. `cancel` is checked between windows: the frames of the windows done
  // so far are returned and stats->cancelled is set. ON_WINDOW, when set, sees the result after each window.
  Prediction predict(const Clip& clip, const PredictOptions& options, const PredictProgress& progress = {},
                     std::atomic<bool>* cancel = nullptr, PredictStats* stats = nullptr,
                     const PredictedSoFar& on_window = {}) override;

  // Raw network outputs for images [B, N, 3, H, W] float32 RGB in [0,1], as the reference returns
  // them (local_points, conf, camera_poses, points, segmentation, motion: [B, N+M, ...], logits
  // unsquashed); with `intermediates`, also the parity fixtures' intermediate tensors by name.
  // Float32 on `device` (CUDA without TF32, so the fixtures' tolerance can hold there too), or with
  // `bf16_trunk` the trunk in bfloat16 as `--bf16` runs it (to measure its error; no intermediates then).
  std::map<std::string, NpyArray> run_arrays(const NpyArray& images, int future, bool kv_cache = true,
                                             bool intermediates = false, Device device = Device::Cpu,
                                             bool bf16_trunk = false);

 private:
  struct Impl;
  explicit Predictor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfg
