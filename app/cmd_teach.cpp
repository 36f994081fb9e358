// `lfg4d teach`: teacher files for `lfg4d train` from a user's own clips and a real checkpoint (the
// paper's method; recon/teach/teacher_files.h). The teacher runs with all N + M frames of each of the
// student's windows observed; a TorchScript segmenter adds semantics; motion pseudo-labels come
// from optical-flow tracks of the first frame's objects, lifted with the teacher's point maps.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/unique_stems.h"
#include "app/model_flags.h"
#include "app/semantics_flags.h"
#include "pipeline/pipeline.h"
#include "app/number_checks.h"
#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/model/predictor.h"
#include "recon/model/segmenter.h"
#include "recon/teach/teacher_files.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

struct TeachCommand {
  ModelFlags model;
  ClipFlags clip = [] {
    ClipFlags c;
    c.hz = 10;  // as run and view sample
    return c;
  }();
  SemanticsFlags semantics;  // the street teacher's by default; --seg-model: a TorchScript segmenter's
  std::vector<std::string> clips;
  std::string out, seg_model;
  int student_observed = 3, student_future = 3;
  teach::MotionLabelOptions motion;
};

void run_teach(TeachCommand opt) {
  std::vector<std::pair<std::string, std::string>> inputs{{"--model", model_path(opt.model).string()}};
  for (const std::string& c : opt.clips) inputs.push_back({"clip", c});
  if (!opt.seg_model.empty()) inputs.push_back({"--seg-model", opt.seg_model});
  refuse_output_over_input("--out", opt.out, inputs);
  // The teacher sees every frame the student will be asked for: N observed and M future.
  opt.model.observed = opt.student_observed + opt.student_future;
  opt.model.future = 0;
  PredictOptions options = to_predict_options(opt.model);
  options.aspect = opt.clip.aspect_mode();
  Predictor teacher = load_predictor(opt.model);
  // Every frame a teacher file holds is an observed frame of the teacher's window, so all of them get
  // the segmenter's semantics.
  pipeline::LoadSegmenter segmenter = opt.semantics.loader();
  std::unique_ptr<Segmenter> script;
  if (!opt.seg_model.empty()) {
    script = std::make_unique<Segmenter>(Segmenter::load(opt.seg_model));
    segmenter = pipeline::given(*script);
  }
  const pipeline::Semantics semantics = script ? pipeline::Semantics::Teacher : opt.semantics.semantics();
  ensure_writable_dir(opt.out);
  const std::vector<std::string> stems = unique_stems(opt.clips);

  nlohmann::json manifest = {{"model", model_path(opt.model).string()},
                             {"semantics", pipeline::semantics_name(semantics)},
                             {"seg_model", script ? opt.seg_model : opt.semantics.teacher_path().string()},
                             {"student_observed", opt.student_observed},
                             {"student_future", opt.student_future},
                             {"motion",
                              {{"threshold", opt.motion.threshold},
                               {"min_moving_steps", opt.motion.min_moving_steps},
                               {"min_pixels", opt.motion.min_pixels}}},
                             {"clips", nlohmann::json::array()}};
  int files = 0;
  for (size_t c = 0; c < opt.clips.size(); ++c) {
    pipeline::Options stages;
    stages.decode = opt.clip.clip_options();
    stages.last = pipeline::Stage::Decode;
    Clip clip = pipeline::run(pipeline::Input::clip_file(opt.clips[c]), stages).clip;
    if (static_cast<int>(clip.size()) < opt.model.observed)
      throw file_error(opt.clips[c], "has " + std::to_string(clip.size()) + " sampled frames; a teacher window needs " +
                                         std::to_string(opt.model.observed) + " (N + M)");
    // The teacher's own poses are the targets: no refinement. Finished windows wait in a per-clip
    // cache, so an interrupted run resumes where it stopped; the cache goes once the clip's files are written.
    stages.predict = options;
    stages.predict.cache_dir = fs::path(opt.out) / ".cache" / stems[c];
    stages.last = pipeline::Stage::Predict;
    stages.semantics = semantics;
    const Prediction prediction =
        pipeline::run(pipeline::Input::decoded(std::move(clip)), stages, {pipeline::given(teacher), segmenter}).prediction;
    nlohmann::json clip_json = {{"clip", opt.clips[c]}, {"windows", nlohmann::json::array()}};
    for (int w = 0; w < prediction.num_windows(); ++w) {
      char name[32];
      std::snprintf(name, sizeof name, "-w%04d.npz", w);
      const teach::TeacherWindow t =
          teach::write_teacher_window(prediction, w, opt.motion, fs::path(opt.out) / (stems[c] + name));
      clip_json["windows"].push_back({{"file", t.file.filename().string()},
                                      {"frames", t.frames},
                                      {"instances", t.motion.instances},
                                      {"dynamic", t.motion.dynamic}});
      ++files;
    }
    std::error_code ignored;
    fs::remove_all(stages.predict.cache_dir, ignored);
    spdlog::info("{}: {} teacher windows of {} frames at {}x{}", opt.clips[c], prediction.num_windows(),
                 opt.model.observed, prediction.width, prediction.height);
    manifest["clips"].push_back(clip_json);
  }
  std::error_code ignored;
  fs::remove(fs::path(opt.out) / ".cache", ignored);  // empty once every clip is done
  write_file_atomic(fs::path(opt.out) / "teach.json", manifest.dump(1));
  std::printf("wrote %d teacher files to %s (list: teach.json); train on them with \"data\": {\"source\": "
              "\"teacher_files\", \"teacher_dir\": \"%s\"}\n",
              files, opt.out.c_str(), opt.out.c_str());
}

}  // namespace

void add_teach(CLI::App& root) {
  auto* cmd = root.add_subcommand("teach", "Write teacher files for lfg4d train from clips and a real checkpoint (pi3 / LFG)");
  auto opt = std::make_shared<TeachCommand>();
  cmd->add_option("clips", opt->clips, "Video files or folders of frames")->required();
  cmd->add_option("--out", opt->out, "Folder for the teacher files (one .npz per window) and teach.json")->required();
  ModelFlagSet set;
  set.window = false;
  set.model_help = "Teacher weights (.safetensors: pi3 or LFG; it sees N + M frames at once)";
  add_model_flags(*cmd, opt->model, set);
  // No default: the bundled model's frame-order table takes at most its N observed frames.
  cmd->get_option("--model")->required();
  add_model_clip_flags(*cmd, opt->clip);
  cmd->remove_option(cmd->get_option("--intrinsics"));  // teach refines no poses: the teacher's are the targets
  cmd->add_option("--student-observed", opt->student_observed, "The student's observed frames per window (N)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--student-future", opt->student_future, "The student's future frames per window (M)")
      ->capture_default_str()
      ->check(non_negative_number());
  add_semantics_flags(*cmd, opt->semantics);
  cmd->add_option("--seg-model", opt->seg_model,
                  "Instead of the street teacher: a TorchScript segmenter for the semantic targets: input [1,3,H,W] "
                  "RGB in [0,1], output [1,7,h,w] logits in LFG's class order (recon/model/segmenter.h)")
      ->check(CLI::ExistingFile)
      ->excludes("--teacher");
  cmd->add_option("--motion-threshold", opt->motion.threshold,
                  "An object moves on a step when its tracks' median 3D step exceeds this times the window's mean point distance")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--min-moving-steps", opt->motion.min_moving_steps, "Steps an object must move on to be dynamic (K_min)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->footer(
      "The teacher runs on windows of N + M frames (--stride: sampled frames between window starts, default\n"
      "N + M - 1); each window becomes one file, the student's N observed frames first. Every frame's semantics\n"
      "come from the street teacher (ESPNetv2 on Cityscapes, bundled), or --seg-model's TorchScript segmenter;\n"
      "--semantics model keeps the checkpoint's own (none for pi3), and motion objects then come from fusion's\n"
      "geometric motion check instead of vehicle and person regions.");
  cmd->callback([opt] {
    const bool existed = fs::exists(opt->out);
    try {
      run_teach(*opt);
    } catch (...) {  // a model refused before any file was written leaves no empty --out behind
      if (!existed) remove_if_only_folders(opt->out);
      throw;
    }
  });
}

}  // namespace lfg::app
