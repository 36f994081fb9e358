#pragma once
// Whole-clip scoring (`lfg4d eval --scene DIR` or `lfg4d eval --pred P.npz --whole-clip`): one
// trajectory for the whole clip (clip_trajectory.h) against ground truth (trajectory_io.h).
//
// Conventions (also in the report):
//  - the observed cameras, one per source frame, matched to the truth by frame_index (gt.npz, KITTI)
//    or by time (TUM);
//  - ONE Sim(3) Umeyama fit (trajectory_metrics.h) of all camera centres onto the truth's; ATE = RMSE of
//    the aligned centres; RPE between consecutive frames, E = (G_i^-1 G_i+1)^-1 (P_i^-1 P_i+1) with the
//    aligned poses (translation in truth units, after the fit's scale), mean rotation in degrees and
//    mean translation;
//  - path length = sum of distances between consecutive (aligned) centres;
//  - heading: "up" is the mean of the truth cameras' up axes (-y, OpenCV axes); heading_abs = sum of
//    |yaw steps| about up, a yaw step being the signed angle between consecutive optical axes projected
//    onto the plane normal to up (positive counter-clockwise seen from above, i.e. right-handed about
//    up); heading_net = the signed sum; end_rotation = the rotation angle between the first and the
//    last camera (independent of the fit);
//  - baselines, each fitted like the prediction: zero motion (every camera at the first camera's pose:
//    all centres equal, so the fit degenerates to a translation onto the truth's mean centroid with
//    scale 1 and ATE is the RMS of the true centres about their mean), and constant velocity (camera k
//    at the first camera's rotation, its centre moved along the first camera's optical axis by
//    (t_k - t_0) units; the fit's scale sets the speed; frame_index replaces time when times do not
//    increase);
//  - static cloud (scene folder and gt.npz only): cloud_metrics.h, after the prediction's Sim(3).
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "recon/metrics/cloud_metrics.h"
#include "recon/metrics/trajectory_io.h"
#include "recon/metrics/trajectory_metrics.h"
#include "recon/scene.h"

namespace lfg::metrics {

struct MotionSummary {
  double path_length = 0;
  double heading_abs_deg = 0, heading_net_deg = 0, end_rotation_deg = 0;
};
MotionSummary summarise_motion(const std::vector<Eigen::Matrix4d>& cam_to_world, const Eigen::Vector3d& up);

// Unit mean of the cameras' up axes (-y); -y of the world when they cancel out.
Eigen::Vector3d up_axis(const std::vector<Eigen::Matrix4d>& cam_to_world);

struct WholeClipScores {
  TrajectoryScores trajectory;  // ATE, mean RPE, frames, pairs
  Sim3 alignment;               // estimate -> truth
  // Without the scale: ATE after the rigid fit alone, and the path in the estimate's own units, which
  // are the truth's when the scene is metric (Scene4D::metres_per_unit) and the truth is in metres.
  double ate_unscaled = 0, path_length_unscaled = 0;
  MotionSummary motion;         // of the aligned estimate
};
WholeClipScores score_whole_clip(const std::vector<Eigen::Matrix4d>& estimate, const std::vector<Eigen::Matrix4d>& truth,
                                 const Eigen::Vector3d& up);

std::vector<Eigen::Matrix4d> zero_motion_baseline(const std::vector<TrajectoryFrame>& frames);
std::vector<Eigen::Matrix4d> constant_velocity_baseline(const std::vector<TrajectoryFrame>& frames);

struct SceneEvalReport {
  std::string source, source_kind;  // the scene folder or prediction file; "scene" or "prediction"
  std::string ground_truth, ground_truth_format;
  int frames = 0, first_frame = 0, last_frame = 0;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  MotionSummary truth;
  WholeClipScores prediction, zero_motion, constant_velocity;
  CloudScores cloud;
  std::vector<std::string> notes;
};

// `static_cloud` (a scene folder's) may be null. Throws lfg::Error naming `source` for fewer than 3
// frames, and the ground-truth file for a frame it has no pose for.
SceneEvalReport evaluate_whole_clip(const std::vector<TrajectoryFrame>& trajectory, const GroundTruth& truth,
                                    const std::string& source, const std::string& source_kind,
                                    const PointCloud* static_cloud);

nlohmann::json scene_report_json(const SceneEvalReport& report);
std::string scene_report_table(const SceneEvalReport& report);

// Documentation of every JSON key, for `lfg4d eval --help` and docs/evaluation.md.
extern const char* const kSceneEvalJsonKeys;

}  // namespace lfg::metrics
