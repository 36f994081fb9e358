// `lfg4d validate`: a model's scores on held-out synthetic clips, averaged over the clips, with the
// observed, future and static-baseline columns of the paper's tables, and on CamVid's val split. The
// protocol is pipeline/validation.h; this file parses, calls and prints.
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "app/model_flags.h"
#include "app/semantics_flags.h"
#include "app/number_checks.h"
#include "pipeline/validation.h"
#include "recon/atomic_file.h"
#include "recon/metrics/evaluate.h"
#include "recon/model/predictor.h"
#include "recon/semantics.h"

namespace lfg::app {
namespace {

struct ValidateCommand {
  ModelFlags model;
  SemanticsFlags semantics;
  std::string out, camvid;
  int clips = 12;
  uint64_t seed = 2000000;
  bool json = false;
};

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
  const PredictOptions po = to_predict_options(opt.model);
  const std::string model_path = app::model_path(opt.model).string();
  Predictor predictor = Predictor::load(model_path);
  nlohmann::json camvid;
  if (!opt.camvid.empty()) {
    std::unique_ptr<StreetSegmenter> teacher;
    if (opt.semantics.semantics() == pipeline::Semantics::Teacher)
      teacher = std::make_unique<StreetSegmenter>(StreetSegmenter::load(opt.semantics.teacher_path()));
    camvid = pipeline::validate_camvid(predictor, po, opt.camvid, teacher.get());
    spdlog::info("validate: CamVid val scored ({} frames)", camvid["frames"].get<int>());
  }
  nlohmann::json mean = pipeline::validate_synthetic(predictor, po, model_path, {opt.clips, opt.seed});
  const int observed = mean["clips"]["observed"], future = mean["clips"]["future"];
  const int width = mean["clips"]["width"], height = mean["clips"]["height"];
  if (!camvid.is_null()) mean["camvid"] = camvid;
  if (!opt.out.empty()) write_file_atomic(opt.out, mean.dump(1) + "\n");
  if (opt.json) {
    std::cout << mean.dump(2) << "\n";
    return;
  }
  std::cout << "lfg4d validate: " << model_path << "\n"
            << opt.clips << " held-out synthetic clips (seeds " << opt.seed << ".." << opt.seed + opt.clips - 1
            << ", 2/5/10 Hz in turn), " << width << "x" << height << ", " << observed << " observed + "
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
  opt->semantics.source = "model";  // validate scores the model; --semantics teacher scores the teacher in its place
  add_semantics_flags(*cmd, opt->semantics);
  cmd->add_option("--clips", opt->clips, "Held-out clips to render and score")->check(positive_number());
  cmd->add_option("--seed", opt->seed, "Seed of the first clip (the trainer never uses seeds >= 1000000 for training)");
  cmd->add_option("--out", opt->out, "Also write the mean report as JSON to this file");
  cmd->add_option("--camvid", opt->camvid,
                  "Also score semantics on CamVid's val split in this folder (e.g. ../shared/data/camvid)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--json", opt->json, "Print JSON (lfg4d eval's keys, averaged over clips) instead of a table");
  cmd->callback([opt] { run_validate(*opt); });
}

}  // namespace lfg::app
