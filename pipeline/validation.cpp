#include "pipeline/validation.h"

#include <spdlog/spdlog.h>

#include "recon/datasets/camvid.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/metrics/camvid_scores.h"
#include "recon/metrics/evaluate.h"
#include "recon/synth/world.h"

namespace lfg::pipeline {
namespace {

// Clip i is rendered at 2, 5 or 10 Hz in turn, the frame rates the trainer samples.
constexpr double kRates[3] = {2, 5, 10};

// The first `observed` frames of a synthetic clip, as `lfg4d predict --max-frames N` would read them.
Clip observed_frames(const SynthClip& synth, double hz, int observed) {
  Clip clip;
  clip.source = "synthetic";
  clip.fps = hz;
  clip.source_frames = observed;
  clip.intrinsics = synth.K;
  for (int f = 0; f < observed; ++f) clip.add(synth.frames[f], f);  // every frame a tick: index f, time f / hz
  return clip;
}

}  // namespace

nlohmann::json validate_camvid(WindowPredictor& model, PredictOptions po, const std::filesystem::path& dir,
                               FrameSegmenter* teacher) {
  po.size = {};  // the checkpoint's own size; CamVid's 4:3 frames get its centre crop, as in predict
  const NetworkView view = model.network_view(camvid::kWidth, camvid::kHeight, po);
  NetworkView teacher_view = view;  // the same crop, at the teacher's size (as the pipeline's predict stage)
  if (teacher && teacher->input_size().width > 0) {
    teacher_view.width = teacher->input_size().width;
    teacher_view.height = teacher->input_size().height;
  }
  metrics::CamvidScorer observed, future;
  int windows = 0;
  for (const camvid::Run& run : camvid::load_split(dir, "val")) {
    const int n = static_cast<int>(run.frames.size());
    if (n < po.observed) continue;
    for (int start = 0; start < n; start += po.observed) {
      const int first = std::min(start, n - po.observed);  // the last window ends at the run's end
      std::vector<cv::Mat> frames;
      for (int i = 0; i < po.observed; ++i) frames.push_back(camvid::read_image(run.frames[first + i].image));
      std::vector<PredictedFrame> out = model.predict_window(frames, po);
      for (size_t k = 0; k < out.size(); ++k) {
        const int index = first + static_cast<int>(k);
        if (index >= n || (!out[k].is_future && index < start)) continue;  // scored by the window before
        if (teacher && !out[k].is_future)
          out[k].semantics = teacher->probabilities(teacher_view.apply(frames[k]), view.width, view.height);
        const cv::Mat labels = view.apply_labels(camvid::read_allowed(run.frames[index].label));
        (out[k].is_future ? future : observed).add(labels, out[k], view.width, view.height);
      }
      ++windows;
    }
  }
  return {{"observed", metrics::segmentation_json(observed.scores())},
          {"future", metrics::segmentation_json(future.scores())},
          {"frames", observed.frames()},
          {"future_frames", future.frames()},
          {"windows", windows},
          {"dir", dir.string()},
          {"view", view.to_json()}};
}


nlohmann::json validate_synthetic(WindowPredictor& model, PredictOptions po, const std::string& model_path,
                                  const SyntheticValidation& protocol) {
  const int future = model.future_frames(po);
  if (future == 0) throw file_error(model_path, "predicts no future frames (a pi3 checkpoint?): nothing to validate");
  po.future = future;
  // Clips are rendered at the size the network takes (--size, else the checkpoint's, e.g. 224x126 for
  // the bundled model, else the paper's 518x294 rule), so nothing is resized between synth and predict.
  const InputSize size = model.input_size(518, 294, po);
  po.size = size;
  const int observed = po.observed;
  std::vector<nlohmann::json> reports;
  for (int i = 0; i < protocol.clips; ++i) {
    SynthOptions so;
    so.seed = protocol.first_seed + static_cast<uint64_t>(i);
    so.frames = observed + future;
    so.hz = kRates[i % 3];
    so.width = size.width;
    so.height = size.height;
    const SynthClip synth = render_synthetic_clip(so);
    Options options;
    options.predict = po;
    options.last = Stage::Predict;
    const Prediction pred = run(Input::decoded(observed_frames(synth, so.hz, observed)), options, given(model)).prediction;
    const std::string name = "seed " + std::to_string(so.seed) + " at " + std::to_string(static_cast<int>(so.hz)) + " Hz";
    reports.push_back(metrics::report_json(metrics::evaluate(pred, synth.gt, model_path, name)));
    spdlog::info("validate: clip {}/{} ({}) scored", i + 1, protocol.clips, name);
  }
  nlohmann::json mean = metrics::mean_report_json(reports);
  mean["prediction"] = model_path;
  mean["ground_truth"] = "synthetic seeds " + std::to_string(protocol.first_seed) + ".." +
                         std::to_string(protocol.first_seed + protocol.clips - 1);
  mean["clips"] = {{"count", protocol.clips}, {"first_seed", protocol.first_seed}, {"hz", kRates},
                   {"observed", observed},     {"future", future},               {"width", size.width},
                   {"height", size.height}};
  return mean;
}

}  // namespace lfg::pipeline
