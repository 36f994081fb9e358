// `lfg4d validate`: a model's scores on held-out synthetic clips, averaged over the clips, with the
// observed, future and static-baseline columns of the paper's tables. One command reproduces the
// README's validation table: each clip is what `lfg4d synth` renders, the model sees its first N frames
// (`lfg4d predict`) and `lfg4d eval` scores all N + M against the ground truth.
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "app/model_flags.h"
#include "app/fuse_pipeline.h"
#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/datasets/camvid.h"
#include "recon/metrics/camvid_scores.h"
#include "recon/metrics/evaluate.h"
#include "recon/model/predictor.h"
#include "recon/synth/world.h"

namespace lfg::app {
namespace {

struct ValidateCommand {
  ModelFlags model;
  std::string out, camvid;
  int clips = 12;
  uint64_t seed = 2000000;
  bool json = false;
};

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

// CamVid's val split (never trained on) in windows of N consecutive labelled frames, every frame an
// observed frame of exactly one window; each window's future frames are scored against the later
// labels the run has. Returns {"observed": segmentation_json, "future": ..., "frames", "windows", ...}.
nlohmann::json score_camvid(Predictor& predictor, const PredictOptions& po, const std::string& dir) {
  const NetworkView view = predictor.network_view(camvid::kWidth, camvid::kHeight, po);
  metrics::CamvidScorer observed, future;
  int windows = 0;
  for (const camvid::Run& run : camvid::load_split(dir, "val")) {
    const int n = static_cast<int>(run.frames.size());
    if (n < po.observed) continue;
    for (int start = 0; start < n; start += po.observed) {
      const int first = std::min(start, n - po.observed);  // the last window ends at the run's end
      std::vector<cv::Mat> frames;
      for (int i = 0; i < po.observed; ++i) frames.push_back(camvid::read_image(run.frames[first + i].image));
      const std::vector<PredictedFrame> out = predictor.predict_window(frames, po);
      for (size_t k = 0; k < out.size(); ++k) {
        const int index = first + static_cast<int>(k);
        if (index >= n || (!out[k].is_future && index < start)) continue;  // scored by the window before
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
          {"dir", dir},
          {"view", view.to_json()}};
}

std::string camvid_table(const nlohmann::json& c) {
  std::ostringstream t;
  auto row = [&](const std::string& name, const std::string& pointer) {
    t << "  " << name << std::string(name.size() < 22 ? 22 - name.size() : 1, ' ') << metrics::cell(c, "/observed" + pointer)
      << "     " << metrics::cell(c, "/future" + pointer) << "\n";
  };
  t << "  " << std::string(22, ' ') << "observed  future\n";
  row("mIoU (6 classes)", "/miou");
  for (int k = 0; k < kNumClasses; ++k) {
    if (k == static_cast<int>(SemanticClass::TrafficSign)) continue;  // merged into light-or-sign
    const std::string name = k == static_cast<int>(SemanticClass::TrafficLight) ? "light or sign" : kClassNames[k];
    row("IoU " + name, std::string("/iou/") + kClassNames[k]);
  }
  row("pixel accuracy", "/pa");
  return t.str();
}

void run_validate(const ValidateCommand& opt) {
  PredictOptions po = to_predict_options(opt.model);
  const std::string model_path = app::model_path(opt.model).string();
  Predictor predictor = Predictor::load(model_path);
  const int future = predictor.future_frames(po);
  if (future == 0) throw file_error(model_path, "predicts no future frames (a pi3 checkpoint?): nothing to validate");
  po.future = future;
  // Clips are rendered at the size the network takes (--size, else the checkpoint's, e.g. 224x126 for
  // the bundled model, else the paper's 518x294 rule), so nothing is resized between synth and predict.
  const InputSize size = predictor.input_size(518, 294, po);
  po.size = size;
  const int observed = po.observed;

  nlohmann::json camvid;
  if (!opt.camvid.empty()) {
    PredictOptions cpo = po;
    cpo.size = {};  // the checkpoint's own size; CamVid's 4:3 frames get its centre crop, as in predict
    camvid = score_camvid(predictor, cpo, opt.camvid);
    spdlog::info("validate: CamVid val scored ({} frames)", camvid["frames"].get<int>());
  }
  std::vector<nlohmann::json> reports;
  for (int i = 0; i < opt.clips; ++i) {
    SynthOptions so;
    so.seed = opt.seed + static_cast<uint64_t>(i);
    so.frames = observed + future;
    so.hz = kRates[i % 3];
    so.width = size.width;
    so.height = size.height;
    const SynthClip synth = render_synthetic_clip(so);
    const Prediction pred = predictor.predict(observed_frames(synth, so.hz, observed), po);
    const std::string name = "seed " + std::to_string(so.seed) + " at " + std::to_string(static_cast<int>(so.hz)) + " Hz";
    reports.push_back(metrics::report_json(metrics::evaluate(pred, synth.gt, model_path, name)));
    spdlog::info("validate: clip {}/{} ({}) scored", i + 1, opt.clips, name);
  }
  nlohmann::json mean = metrics::mean_report_json(reports);
  mean["prediction"] = model_path;
  mean["ground_truth"] = "synthetic seeds " + std::to_string(opt.seed) + ".." + std::to_string(opt.seed + opt.clips - 1);
  mean["clips"] = {{"count", opt.clips},     {"first_seed", opt.seed}, {"hz", kRates},
                   {"observed", observed}, {"future", future},     {"width", size.width},
                   {"height", size.height}};
  if (!camvid.is_null()) mean["camvid"] = camvid;
  if (!opt.out.empty()) write_file_atomic(opt.out, mean.dump(1) + "\n");
  if (opt.json) {
    std::cout << mean.dump(2) << "\n";
    return;
  }
  std::cout << "lfg4d validate: " << model_path << "\n"
            << opt.clips << " held-out synthetic clips (seeds " << opt.seed << ".." << opt.seed + opt.clips - 1
            << ", 2/5/10 Hz in turn), " << size.width << "x" << size.height << ", " << observed << " observed + "
            << future << " future frames; means over clips\n"
            << "alignment: one fit per clip over all its frames (observed + future); depth on non-sky pixels\n\n"
            << metrics::report_table(mean);
  if (!camvid.is_null())
    std::cout << "\nCamVid val: " << camvid["frames"].get<int>() << " real labelled frames (" << opt.camvid
              << "), " << camvid["view"]["size"][0].get<int>() << "x" << camvid["view"]["size"][1].get<int>()
              << " centre crop; " << camvid["windows"].get<int>() << " windows of " << observed
              << "; light and sign as one class; unlabelled pixels skipped\n"
              << camvid_table(camvid);
}

}  // namespace

void add_validate(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "validate", "Score a model on held-out synthetic clips (means over clips: observed, future, static baseline)");
  auto opt = std::make_shared<ValidateCommand>();
  ModelFlagSet model_flags;
  model_flags.stride = false;  // one window per clip
  add_model_flags(*cmd, opt->model, model_flags);
  cmd->add_option("--clips", opt->clips, "Held-out clips to render and score")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->seed, "Seed of the first clip (the trainer never uses seeds >= 1000000 for training)");
  cmd->add_option("--out", opt->out, "Also write the mean report as JSON to this file");
  cmd->add_option("--camvid", opt->camvid,
                  "Also score semantics on CamVid's val split in this folder (e.g. ../shared/data/camvid)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--json", opt->json, "Print JSON (lfg4d eval's keys, averaged over clips) instead of a table");
  cmd->callback([opt] { run_validate(*opt); });
}

}  // namespace lfg::app
