#include "pipeline/fusion_report.h"

namespace lfg::pipeline {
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

// The geometric method's candidates (fusion/geometric_motion.h) and how much of the frames moves.
nlohmann::json motion_json(const fusion::FuseReport& f) {
  auto share = [](double s) { return s >= 0 ? nlohmann::json(s) : nlohmann::json(); };
  nlohmann::json j = {{"vehicle_pixels_moving", share(f.moving_vehicle_share)}, {"other_pixels_moving", share(f.moving_other_share)}};
  j["tracks"] = nlohmann::json::array();
  for (const auto& t : f.motion_tracks)
    j["tracks"].push_back({{"id", t.id}, {"label", t.label}, {"first_frame", t.first_frame}, {"last_frame", t.last_frame},
                           {"frames", t.frames}, {"steps", t.steps}, {"contact_steps", t.contact_steps},
                           {"residual_px", t.residual_px}, {"speed_mps", t.speed_mps}, {"moving", t.moving}, {"part_of", t.part_of}});
  return j;
}

}  // namespace

nlohmann::json fusion_report_json(const Result& f, double fusion_seconds) {
  nlohmann::json r;
  r["motion_source"] = f.fuse_report.motion_source;
  r["observed_frames"] = f.fuse_report.observed_frames;
  r["future_frames"] = f.fuse_report.future_frames;
  r["held_out_frames"] = f.fuse_report.held_out_frames;
  r["segments"] = f.fuse_report.segments;
  r["chain_scale"] = {{"from", f.fuse_report.chain_scale}, {"ground_scaled_windows", f.fuse_report.ground_scaled_windows}};
  r["filter"] = {{"frames", f.fuse_report.filtered_frames}, {"requests", f.fuse_report.filter_requests}};
  r["voxel_size"] = f.scene.voxel_size;
  r["units"] = {{"name", f.scene.metric() ? "metres" : "model units"}, {"from", f.scene.scale_from},
                {"road_height_model_units", f.fuse_report.road_height}};
  r["observed_pixels"] = counts_json(f.fuse_report.observed);
  r["future_pixels"] = counts_json(f.fuse_report.future);
  r["moving_pixels"] = f.fuse_report.moving_pixels;
  r["motion"] = motion_json(f.fuse_report);
  r["instance_prediction_error"] = prediction_error_json(f.prediction_error);
  r["pose_refinement"] = f.refinement;
  r["warnings"] = f.fuse_report.warnings;
  r["seconds"] = fusion_seconds;
  return r;
}

}  // namespace lfg::pipeline
