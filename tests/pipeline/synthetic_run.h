#pragma once
// What the pipeline tests run: a synthetic clip written as a folder of frames, and a model that answers
// each window with the synthetic world's ground truth of its frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/model/preprocess.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"

namespace lfg::pipeline {
namespace fs = std::filesystem;

// A perfect model: each window of the clip is the synthetic world's ground truth of its frames.
class GroundTruthModel final : public WindowPredictor {
 public:
  explicit GroundTruthModel(Prediction truth) : truth_(std::move(truth)) {}
  InputSize input_size(int width, int height, const PredictOptions&) const override { return {width, height}; }
  NetworkView network_view(int width, int height, const PredictOptions&) const override {
    return fit_network_view(width, height, width, height, AspectMode::Crop);
  }
  int future_frames(const PredictOptions&) const override { return 0; }
  std::vector<PredictedFrame> predict_window(const std::vector<cv::Mat>&, const PredictOptions&) override {
    throw Error("not used");
  }
  Prediction predict(const Clip& clip, const PredictOptions& options, const PredictProgress& progress,
                     std::atomic<bool>* cancel, PredictStats* stats, const PredictedSoFar& on_window) override {
    ++runs;
    Prediction out = truth_;
    out.kind = Prediction::Kind::Prediction;  // so that refinement applies
    out.observed = options.observed;
    out.frames.clear();
    const auto windows = plan_windows(static_cast<int>(clip.size()), options.observed, options.stride);
    PredictStats s;
    for (size_t w = 0; w < windows.size(); ++w) {
      if (cancel && *cancel) {
        s.cancelled = true;
        break;
      }
      for (int k = windows[w].first; k < windows[w].first + windows[w].count; ++k) {
        PredictedFrame f = truth_.frames[clip.frame_index[k]];  // a later part's frames are the truth's from its start
        f.window = static_cast<int>(w);
        out.frames.push_back(std::move(f));
      }
      ++s.windows;
      ++s.computed;
      if (on_window) on_window(out);
      if (progress) progress(static_cast<int>(w) + 1, static_cast<int>(windows.size()));
    }
    if (stats) *stats = s;
    return out;
  }
  int runs = 0;

 private:
  Prediction truth_;
};

struct SyntheticClip {
  fs::path dir, frames;
  SynthClip synth;
  explicit SyntheticClip(const std::string& name, int count = 7) : dir(test::scratch_dir(name)) {
    SynthOptions o;
    o.frames = count;
    o.width = 112;
    o.height = 64;
    o.threads = 1;
    synth = render_synthetic_clip(o);
    frames = dir / "frames";
    fs::create_directories(frames);
    for (int i = 0; i < count; ++i) {
      cv::Mat bgr;
      cv::cvtColor(synth.frames[i], bgr, cv::COLOR_RGB2BGR);
      cv::imwrite((frames / (std::to_string(1000 + i) + ".png")).string(), bgr);
    }
  }
  Options options() const {
    Options o;
    o.decode.fps = 10;
    o.refine.mode = pose::RefineMode::Off;  // exact poses: nothing to refine, and it is quick
    return o;
  }
};

}  // namespace lfg::pipeline
