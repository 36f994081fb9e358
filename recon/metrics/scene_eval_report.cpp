// Presenting a SceneEvalReport: JSON with documented keys, and a terminal table.
#include <cstdio>
#include <sstream>

#include "recon/metrics/evaluate.h"
#include "recon/metrics/scene_eval.h"

namespace lfg::metrics {

const char* const kSceneEvalJsonKeys = R"(Whole-clip JSON keys (lfg4d eval --scene DIR | --pred P.npz --whole-clip, --json); null = not computed:
  mode                              "whole_clip"
  source, source_kind               the scene folder or prediction file; "scene" or "prediction"
  ground_truth, ground_truth_format the truth file; "gt.npz", "kitti" or "tum"
  frames, first_frame, last_frame   observed frames scored (one per source frame) and their frame_index range
  up[3]                             the truth's up axis (mean of its cameras' -y), world frame of the truth
  conventions.{matching,alignment,rpe,path,heading,baselines,static_cloud}   how each figure was computed
  notes[]                           figures skipped and why
  trajectories.{prediction,zero_motion,constant_velocity}, each:
    ate                             RMSE of camera centres after one Sim(3) Umeyama fit over all frames
    rpe_rot_deg, rpe_trans, pairs   mean RPE over consecutive frames (degrees; truth units after the scale)
    sim3_scale                      scale of that fit (estimate -> truth units)
    ate_unscaled                    RMSE of camera centres after a rigid fit alone (no scale): the estimate's
                                    own units against the truth's (metres against metres for a metric scene)
    path_length_unscaled, path_ratio_unscaled   the estimate's own path, and its ratio to the truth's
    path_length, path_ratio         path of the aligned centres, and its ratio to the truth's
    heading_abs_deg, heading_net_deg   sum of |yaw steps| and signed sum, about up (aligned cameras)
    end_rotation_deg                rotation angle between the first and the last camera
  trajectories.ground_truth.{path_length,heading_abs_deg,heading_net_deg,end_rotation_deg}   the truth's
  static_cloud.{accuracy,completeness}   median distance fused static point -> nearest true surface point
                                    and back, / the true scene's median depth (scene folder and gt.npz only)
  static_cloud.{accuracy_abs,completeness_abs,median_depth,fused_points,surface_points}   the same in truth
                                    units, the median depth, and the two point counts used)";

namespace {

using nlohmann::json;

json motion_json(const MotionSummary& m, double truth_path) {
  return {{"path_length", m.path_length},
          {"path_ratio", number_or_null(truth_path > 0, m.path_length / truth_path)},
          {"heading_abs_deg", m.heading_abs_deg},
          {"heading_net_deg", m.heading_net_deg},
          {"end_rotation_deg", m.end_rotation_deg}};
}

json scores_json(const WholeClipScores& s, double truth_path) {
  json j = motion_json(s.motion, truth_path);
  const TrajectoryScores& t = s.trajectory;
  j["ate"] = number_or_null(t.valid, t.ate);
  j["rpe_rot_deg"] = number_or_null(t.pairs > 0, t.rpe_rot_deg);
  j["rpe_trans"] = number_or_null(t.pairs > 0, t.rpe_trans);
  j["pairs"] = t.pairs;
  j["sim3_scale"] = s.alignment.scale;
  j["ate_unscaled"] = number_or_null(t.valid, s.ate_unscaled);
  j["path_length_unscaled"] = s.path_length_unscaled;
  j["path_ratio_unscaled"] = number_or_null(truth_path > 0, s.path_length_unscaled / truth_path);
  return j;
}

json conventions() {
  return {
      {"matching", "observed cameras, one per source frame (the first window observing it); matched to the truth by "
                   "frame_index (gt.npz; KITTI line k = frame k) or by the nearest timestamp within half the median "
                   "frame step (TUM, seconds since the clip's start)"},
      {"alignment", "one Sim(3) Umeyama fit of all camera centres onto the truth's; ATE = RMSE of the aligned centres"},
      {"rpe", "consecutive frames, E = (G_i^-1 G_i+1)^-1 (P_i^-1 P_i+1) with aligned poses; mean rotation angle "
              "(degrees) and mean translation (truth units, after the fit's scale)"},
      {"path", "sum of distances between consecutive aligned centres; path_ratio = that / the truth's"},
      {"heading", "yaw step = signed angle between consecutive optical axes projected onto the plane normal to up "
                  "(right-handed about up); heading_abs = sum of |steps|, heading_net = sum of steps; "
                  "end_rotation = angle of R_first^T R_last"},
      {"baselines", "zero motion: every camera at the first camera's pose; its centres coincide, so the fit is a "
                    "translation onto the truth's mean with scale 1 and ATE = RMS of the true centres about their "
                    "mean. constant velocity: the first camera's rotation, centre moved along its optical axis in "
                    "proportion to time (frame_index when times do not increase), speed set by the fit's scale"},
      {"static_cloud", "fused static points moved by the prediction's Sim(3); true surface = gt world points with "
                       "conf > 0 and motion <= 0.5 of the scored frames, evenly subsampled to at most 1e6 points "
                       "(queries to 2e5); medians of nearest-neighbour distances / the median true depth"}};
}

}  // namespace

nlohmann::json scene_report_json(const SceneEvalReport& r) {
  json j;
  j["mode"] = "whole_clip";
  j["source"] = r.source;
  j["source_kind"] = r.source_kind;
  j["ground_truth"] = r.ground_truth;
  j["ground_truth_format"] = r.ground_truth_format;
  j["frames"] = r.frames;
  j["first_frame"] = r.first_frame;
  j["last_frame"] = r.last_frame;
  j["up"] = {r.up.x(), r.up.y(), r.up.z()};
  j["conventions"] = conventions();
  j["notes"] = r.notes;
  const double truth_path = r.truth.path_length;
  json truth = motion_json(r.truth, truth_path);
  truth.erase("path_ratio");
  j["trajectories"] = {{"prediction", scores_json(r.prediction, truth_path)},
                       {"zero_motion", scores_json(r.zero_motion, truth_path)},
                       {"constant_velocity", scores_json(r.constant_velocity, truth_path)},
                       {"ground_truth", truth}};
  const CloudScores& c = r.cloud;
  j["static_cloud"] = {{"accuracy", number_or_null(c.valid, c.accuracy)},
                       {"completeness", number_or_null(c.valid, c.completeness)},
                       {"accuracy_abs", number_or_null(c.valid, c.accuracy_abs)},
                       {"completeness_abs", number_or_null(c.valid, c.completeness_abs)},
                       {"median_depth", number_or_null(c.valid, c.median_depth)},
                       {"fused_points", c.fused_points},
                       {"surface_points", c.surface_points}};
  return j;
}

std::string scene_report_table(const SceneEvalReport& r) {
  const json j = scene_report_json(r);
  std::ostringstream out;
  out << "lfg4d eval (whole clip): " << r.source_kind << " " << r.source << " against " << r.ground_truth_format << " "
      << r.ground_truth << "\n"
      << r.frames << " observed frames (frame_index " << r.first_frame << ".." << r.last_frame
      << "); one Sim(3) Umeyama fit over all of them per trajectory\n\n";
  const json& t = j["trajectories"];
  const char* keys[4] = {"prediction", "zero_motion", "constant_velocity", "ground_truth"};
  char line[192];
  const char* format = "%-40s %11s %11s %14s %12s\n";
  std::snprintf(line, sizeof line, format, "metric", "prediction", "zero motion", "const velocity", "ground truth");
  out << line;
  auto row = [&](const char* name, const std::string& pointer, int decimals) {
    std::string v[4];
    for (int i = 0; i < 4; ++i) v[i] = cell(t[keys[i]], pointer, decimals);
    std::snprintf(line, sizeof line, format, name, v[0].c_str(), v[1].c_str(), v[2].c_str(), v[3].c_str());
    out << line;
  };
  row("ATE (RMSE, truth units)", "/ate", 3);
  row("RPE rotation deg (mean)", "/rpe_rot_deg", 3);
  row("RPE translation (mean, truth units)", "/rpe_trans", 3);
  row("Sim(3) scale", "/sim3_scale", 4);
  row("ATE without the scale (rigid fit)", "/ate_unscaled", 3);
  row("own path length / truth's", "/path_ratio_unscaled", 3);
  row("path length (truth units)", "/path_length", 3);
  row("path length / truth's", "/path_ratio", 3);
  row("heading change deg (sum |yaw steps|)", "/heading_abs_deg", 2);
  row("heading change deg (net yaw)", "/heading_net_deg", 2);
  row("first-to-last rotation deg", "/end_rotation_deg", 2);
  const json& c = j["static_cloud"];
  std::snprintf(line, sizeof line, format, "static cloud accuracy (x median depth)", cell(c, "/accuracy", 4).c_str(), "", "", "");
  out << line;
  std::snprintf(line, sizeof line, format, "static cloud completeness (x med. depth)", cell(c, "/completeness", 4).c_str(),
                "", "", "");
  out << line;
  if (c["accuracy"].is_number())
    out << "static cloud: " << c["fused_points"] << " fused points, " << c["surface_points"]
        << " true surface points, median true depth " << cell(c, "/median_depth", 3) << "\n";
  out << "\nup axis (truth's world frame): " << cell(j, "/up/0", 3) << " " << cell(j, "/up/1", 3) << " " << cell(j, "/up/2", 3)
      << "; yaw positive counter-clockwise seen from above\n"
      << "zero motion: all cameras at the first; constant velocity: along the first camera's optical axis\n";
  for (const auto& n : r.notes) out << "note: " << n << "\n";
  return out.str();
}

}  // namespace lfg::metrics
