// `lfg4d eval`: scores a prediction against ground truth and prints a table or JSON. Three modes: per
// window (--pred P.npz --gt G.npz); whole clip (--scene DIR, or --pred P.npz --whole-clip, against a
// gt.npz, a KITTI poses.txt or a TUM trajectory); and photometric (--scene DIR --photometric: the
// scene against its own frames, for a clip without ground truth).
#include <algorithm>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/fusion_flags.h"
#include "pipeline/clip_parts.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "recon/metrics/clip_trajectory.h"
#include "recon/metrics/evaluate.h"
#include "recon/metrics/lidar_depth.h"
#include "recon/metrics/scene_eval.h"
#include "recon/prediction_io.h"
#include "render/gl_context.h"
#include "recon/png_file.h"
#include "render/scene_frame_agreement.h"

namespace lfg::app {
namespace {

struct EvalCommand {
  std::string pred, scene, gt, lidar;
  bool whole_clip = false, photometric = false, json = false;
  std::string gl = "auto", figure;
  FuseCommandOptions fuse;  // --whole-clip chains as `lfg4d fuse` does: its defaults and its --pose-refine
};

void per_window(const EvalCommand& c) {
  const Prediction pred = load_prediction(c.pred);
  const Prediction gt = load_prediction(c.gt);
  const metrics::EvalReport report = metrics::evaluate(pred, gt, c.pred, c.gt);
  if (c.json) std::cout << metrics::report_json(report).dump(2) << "\n";
  else std::cout << metrics::report_table(report);
}

void whole_clip(const EvalCommand& c) {
  const metrics::GroundTruth truth = metrics::load_ground_truth(c.gt);
  metrics::SceneEvalReport report;
  if (!c.scene.empty() && pipeline::is_parts_folder(c.scene)) {
    // A long clip in parts: the whole clip's path; each part's cloud is scored alone (--scene DIR/part-NNN).
    report = metrics::evaluate_whole_clip(pipeline::parts_trajectory(c.scene), truth, c.scene, "parts", nullptr);
    auto& notes = report.notes;
    notes.erase(std::remove_if(notes.begin(), notes.end(), [](const std::string& n) { return n.rfind("static cloud", 0) == 0; }),
                notes.end());
    notes.push_back("static cloud accuracy/completeness skipped: each part of a long clip has its own cloud (score one with --scene " +
                    c.scene + "/part-NNN)");
  } else if (!c.scene.empty()) {
    const Scene4D scene = fusion::load_scene(c.scene);
    report = metrics::evaluate_whole_clip(metrics::scene_trajectory(scene), truth, c.scene, "scene", &scene.static_cloud);
  } else {
    // Refined and chained exactly as `lfg4d fuse` does with its default options.
    pipeline::Options options = to_pipeline_options(c.fuse, {});
    options.last = pipeline::Stage::Refine;
    const pipeline::Result refined = pipeline::run(pipeline::Input::predicted(load_prediction(c.pred), c.pred), options);
    const nlohmann::json& refinement = refined.refinement;
    std::vector<metrics::TrajectoryFrame> trajectory;
    try {
      trajectory = metrics::chained_trajectory(refined.prediction, options.fuse.filter, options.fuse.chain);
    } catch (const Error& e) {
      throw file_error(c.pred, e.what());
    }
    report = metrics::evaluate_whole_clip(trajectory, truth, c.pred, "prediction", nullptr);
    if (refinement.is_object())
      report.notes.push_back("pose refinement (" + refinement["mode"].get<std::string>() + "): " +
                             std::to_string(refinement["applied"].get<int>()) + " of " +
                             std::to_string(refinement["windows"].size()) + " windows refined before chaining");
  }
  if (c.json) std::cout << metrics::scene_report_json(report).dump(2) << "\n";
  else std::cout << metrics::scene_report_table(report);
}

void lidar(const EvalCommand& c) {
  const metrics::LidarDepthReport report = metrics::evaluate_lidar_depth(load_prediction(c.pred), c.lidar);
  if (c.json) std::cout << metrics::lidar_report_json(report).dump(2) << "\n";
  else std::cout << metrics::lidar_report_table(report, c.pred, c.lidar);
}

void photometric(const EvalCommand& c) {
  pipeline::Options options;
  options.last = pipeline::Stage::Splats;
  const pipeline::Result r = pipeline::run(pipeline::Input::scene_folder(c.scene), options);
  auto context = render::create_offscreen_context(render::parse_context_kind(c.gl));
  cv::Mat figure;
  const metrics::PhotometricReport report =
      render::scene_frame_agreement(r.scene, r.splats, c.scene, c.figure.empty() ? nullptr : &figure);
  if (!c.figure.empty()) {
    if (figure.empty()) throw file_error(c.scene, "no frame was scored, so there is no figure to write");
    write_png(c.figure, figure);
  }
  if (c.json) std::cout << metrics::photometric_report_json(report).dump(2) << "\n";
  else std::cout << metrics::photometric_report_table(report);
}

}  // namespace

void add_eval(CLI::App& root) {
  auto* cmd = root.add_subcommand("eval", "Score a prediction or a fused scene against ground truth (per window, or the whole clip)");
  auto opt = std::make_shared<EvalCommand>();
  auto* input = cmd->add_option_group("Input", "What to score (exactly one)");
  auto* pred = input->add_option("--pred", opt->pred, "Prediction .npz (lfg4d predict): scored per window, or as one trajectory with --whole-clip")->check(CLI::ExistingFile);
  auto* scene = input->add_option("--scene", opt->scene, "Scene folder (lfg4d fuse / run): whole-clip scoring of its trajectory and static cloud")
      ->check(CLI::ExistingDirectory);
  input->require_option(1);
  auto* gt = cmd->add_option("--gt", opt->gt,
                             "Ground truth: a gt.npz (lfg4d synth); whole clip also a KITTI poses.txt or a TUM trajectory")
                  ->check(CLI::ExistingFile);
  auto* photometric_flag = cmd->add_flag("--photometric", opt->photometric,
                "No ground truth: draw the scene through each observed camera and score it against that frame "
                "(PSNR, SSIM, coverage; the previous frame as reference)")
      ->needs(scene)
      ->excludes(gt);
  cmd->add_option("--gl", opt->gl, "GL context for --photometric: auto (LFG_GL, else EGL then OSMesa) | egl | osmesa")
      ->capture_default_str();
  cmd->add_option("--figure", opt->figure,
                  "With --photometric: a PNG of the five worst frames, each row the frame, the scene drawn through its "
                  "camera (holes black) and their difference")
      ->needs(photometric_flag);
  cmd->add_option("--lidar", opt->lidar,
                  "Score the prediction's observed-frame depth against LiDAR depth PNGs of its source frames (KITTI's "
                  "depth format, sorted by name: ../shared/clips/kitti-raw-lidar/depth_lidar), one median scale for the clip")
      ->check(CLI::ExistingDirectory)
      ->needs(pred)
      ->excludes(gt)
      ->excludes(photometric_flag);
  cmd->add_flag("--whole-clip", opt->whole_clip,
                "Refine and chain the prediction's windows as lfg4d fuse does (--pose-refine) and score the whole clip")
      ->needs(pred);
  add_pose_refine_options(*cmd, opt->fuse.pose_refine);
  cmd->add_flag("--json", opt->json, "Print JSON instead of a table");
  cmd->footer("Per window (--pred P.npz --gt G.npz). " + std::string(metrics::kEvalJsonKeys) + "\n\n" +
              metrics::kSceneEvalJsonKeys + "\n\n" +
              metrics::kPhotometricJsonKeys + "\n");
  cmd->callback([opt, cmd] {
    for (const char* flag : {"--pose-refine", "--travel"})
      if (cmd->count(flag) > 0 && !opt->whole_clip)
        throw CLI::ValidationError(flag, "applies to --whole-clip only (a scene folder is already fused)");
    if (opt->photometric) return photometric(*opt);
    if (!opt->lidar.empty()) return lidar(*opt);
    if (opt->gt.empty()) throw CLI::RequiredError("--gt (or --photometric with --scene)");
    if (opt->scene.empty() && !opt->whole_clip) per_window(*opt);
    else whole_clip(*opt);
  });
}

}  // namespace lfg::app
