#include "recon/fuse_to_folder.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "recon/atomic_file.h"
#include "recon/fusion/scene_io.h"

namespace lfg {
namespace {

nlohmann::json error_json(const fusion::PredictionErrorStats& s) {
  return {{"pairs", s.pairs}, {"mean_translation", s.mean_translation}, {"max_translation", s.max_translation},
          {"mean_rotation_deg", s.mean_rotation_deg}};
}

// Predicted-versus-later-observed poses of the moving objects.
nlohmann::json prediction_error_json(const fusion::PredictionErrorReport& e) {
  nlohmann::json j;
  j["all"] = error_json(e.all);
  j["by_horizon"] = nlohmann::json::array();
  for (const auto& h : e.horizons) {
    nlohmann::json row = error_json(h.stats);
    row["horizon"] = h.horizon;
    j["by_horizon"].push_back(row);
  }
  j["by_instance"] = nlohmann::json::array();
  for (const auto& i : e.instances) {
    nlohmann::json row = error_json(i.stats);
    row["instance"] = i.instance_id;
    j["by_instance"].push_back(row);
  }
  return j;
}

nlohmann::json counts_json(const fusion::FilterCounts& c) {
  return {{"total", c.total}, {"kept", c.kept}, {"non_finite", c.non_finite}, {"behind_camera", c.behind_camera},
          {"low_confidence", c.low_confidence}, {"sky", c.sky}, {"depth_edge", c.depth_edge}, {"normal_edge", c.normal_edge}};
}

}  // namespace

nlohmann::json fusion_report_json(const FusedFolder& f) {
  nlohmann::json r;
  r["motion_source"] = f.report.motion_source;
  r["observed_frames"] = f.report.observed_frames;
  r["future_frames"] = f.report.future_frames;
  r["held_out_frames"] = f.report.held_out_frames;
  r["segments"] = f.report.segments;
  r["chain_scale"] = {{"from", f.report.chain_scale}, {"ground_scaled_windows", f.report.ground_scaled_windows}};
  r["voxel_size"] = f.scene.voxel_size;
  r["observed_pixels"] = counts_json(f.report.observed);
  r["future_pixels"] = counts_json(f.report.future);
  r["moving_pixels"] = f.report.moving_pixels;
  r["instance_prediction_error"] = prediction_error_json(f.prediction_error);
  r["pose_refinement"] = f.refinement;
  r["warnings"] = f.report.warnings;
  r["seconds"] = f.seconds;
  return r;
}

FusedFolder fuse_to_folder(Prediction& prediction, const fusion::FuseOptions& fuse, const pose::RefineOptions& refine,
                           const std::filesystem::path& out) {
  FusedFolder f;
  f.refinement = pose::refine_poses_once(prediction, refine);
  const auto start = std::chrono::steady_clock::now();
  f.scene = fusion::fuse_prediction(prediction, fuse, &f.report);
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& w : f.report.warnings) spdlog::warn("{}", w);
  f.prediction_error = fusion::instance_prediction_errors(f.scene);
  fusion::save_scene(f.scene, out);
  write_file_atomic(out / "fusion_report.json", fusion_report_json(f).dump(1) + "\n");
  return f;
}

}  // namespace lfg
