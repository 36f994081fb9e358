#pragma once
// The viewer's model in the inference tests: the bundled Predictor, loaded on first use as `lfg4d view`
// loads it, behind a WindowPredictor that records what each run reported and can hold a run at its
// start (the pipeline hands the viewer the decoded frames just before) until a test lets it go.
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "pipeline/pipeline.h"
#include "recon/model/lazy_loaded.h"
#include "recon/model/predictor.h"

namespace lfg::test {

class RecordingModel final : public WindowPredictor {
 public:
  explicit RecordingModel(const std::filesystem::path& weights) : model_(weights) {}

  InputSize input_size(int width, int height, const PredictOptions& options) const override {
    return model_.get().input_size(width, height, options);
  }
  NetworkView network_view(int width, int height, const PredictOptions& options) const override {
    return model_.get().network_view(width, height, options);
  }
  int future_frames(const PredictOptions& options) const override { return model_.get().future_frames(options); }
  std::vector<PredictedFrame> predict_window(const std::vector<cv::Mat>& frames, const PredictOptions& options) override {
    return model_.get().predict_window(frames, options);
  }
  Prediction predict(const Clip& clip, const PredictOptions& options, const PredictProgress& progress,
                     std::atomic<bool>* cancel, PredictStats* stats, const PredictedSoFar& on_window) override {
    if (hold_) hold_(clip, options, cancel);
    PredictStats own;
    Prediction p = model_.get().predict(clip, options, progress, cancel, &own, on_window);
    if (stats) *stats = own;
    std::lock_guard<std::mutex> lock(mutex_);
    runs_.push_back(own);
    return p;
  }

  // Called at the start of each run with its clip, options and cancel flag (set when the viewer
  // cancels the load).
  using Hold = std::function<void(const Clip& clip, const PredictOptions& options, std::atomic<bool>* cancel)>;
  void hold_with(Hold hold) { hold_ = std::move(hold); }
  PredictStats last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return runs_.empty() ? PredictStats{} : runs_.back();
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return runs_.size();
  }
  pipeline::LoadModel loader() {
    return [this]() -> WindowPredictor& {
      model_.get();  // the weights load here, beside the decoding, as in `lfg4d view`
      return *this;
    };
  }

 private:
  mutable LazyLoaded<Predictor> model_;
  Hold hold_;
  std::mutex mutex_;
  std::vector<PredictStats> runs_;
};

}  // namespace lfg::test
