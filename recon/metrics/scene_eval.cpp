#include "recon/metrics/scene_eval.h"

#include <Eigen/Geometry>
#include <cmath>

#include "recon/error.h"

namespace lfg::metrics {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

Eigen::Vector3d centre(const Eigen::Matrix4d& pose) { return pose.topRightCorner<3, 1>(); }

// The optical axis projected onto the plane normal to `up`, unit length (zero when it points along up).
Eigen::Vector3d heading(const Eigen::Matrix4d& pose, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = pose.block<3, 1>(0, 2);
  const Eigen::Vector3d flat = forward - forward.dot(up) * up;
  return flat.norm() > 1e-9 ? Eigen::Vector3d(flat.normalized()) : Eigen::Vector3d::Zero();
}

}  // namespace

Eigen::Vector3d up_axis(const std::vector<Eigen::Matrix4d>& cam_to_world) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Matrix4d& pose : cam_to_world) sum -= pose.block<3, 1>(0, 1);
  return sum.norm() > 1e-9 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d(0, -1, 0);
}

MotionSummary summarise_motion(const std::vector<Eigen::Matrix4d>& poses, const Eigen::Vector3d& up) {
  MotionSummary m;
  for (size_t i = 1; i < poses.size(); ++i) {
    m.path_length += (centre(poses[i]) - centre(poses[i - 1])).norm();
    const Eigen::Vector3d a = heading(poses[i - 1], up), b = heading(poses[i], up);
    if (a.isZero() || b.isZero()) continue;
    const double step = std::atan2(up.dot(a.cross(b)), a.dot(b)) * kDegrees;
    m.heading_abs_deg += std::abs(step);
    m.heading_net_deg += step;
  }
  if (poses.size() > 1)
    m.end_rotation_deg = rotation_angle_deg(poses.front().topLeftCorner<3, 3>().transpose() * poses.back().topLeftCorner<3, 3>());
  return m;
}

WholeClipScores score_whole_clip(const std::vector<Eigen::Matrix4d>& estimate, const std::vector<Eigen::Matrix4d>& truth,
                                 const Eigen::Vector3d& up) {
  std::vector<Eigen::Vector3d> estimated_centres, true_centres;
  for (const Eigen::Matrix4d& pose : estimate) estimated_centres.push_back(centre(pose));
  for (const Eigen::Matrix4d& pose : truth) true_centres.push_back(centre(pose));
  WholeClipScores s;
  s.alignment = umeyama_sim3(estimated_centres, true_centres);
  std::vector<Eigen::Matrix4d> aligned;
  for (const Eigen::Matrix4d& pose : estimate) aligned.push_back(s.alignment.apply(pose));
  TrajectoryAccumulator acc;
  for (size_t i = 0; i < aligned.size(); ++i) {
    acc.add_residual(true_centres[i], centre(aligned[i]));
    if (i > 0) acc.add_pair(relative_pose_error(truth[i - 1], truth[i], aligned[i - 1], aligned[i]));
  }
  s.trajectory = acc.scores();
  s.motion = summarise_motion(aligned, up);
  const Sim3 rigid = umeyama_sim3(estimated_centres, true_centres, false);
  double squared = 0;
  for (size_t i = 0; i < estimated_centres.size(); ++i) {
    squared += (rigid.apply(estimated_centres[i]) - true_centres[i]).squaredNorm();
    if (i > 0) s.path_length_unscaled += (estimated_centres[i] - estimated_centres[i - 1]).norm();
  }
  s.ate_unscaled = estimated_centres.empty() ? 0 : std::sqrt(squared / estimated_centres.size());
  return s;
}

std::vector<Eigen::Matrix4d> zero_motion_baseline(const std::vector<TrajectoryFrame>& frames) {
  return std::vector<Eigen::Matrix4d>(frames.size(), frames.empty() ? Eigen::Matrix4d::Identity() : frames[0].cam_to_world);
}

std::vector<Eigen::Matrix4d> constant_velocity_baseline(const std::vector<TrajectoryFrame>& frames) {
  std::vector<Eigen::Matrix4d> out;
  if (frames.empty()) return out;
  bool increasing = true;
  for (size_t k = 1; k < frames.size(); ++k) increasing &= frames[k].time > frames[k - 1].time;
  const Eigen::Matrix4d& first = frames[0].cam_to_world;
  for (const TrajectoryFrame& f : frames) {
    const double ticks = increasing ? f.time - frames[0].time : f.frame_index - frames[0].frame_index;
    Eigen::Matrix4d pose = first;
    pose.topRightCorner<3, 1>() += ticks * first.block<3, 1>(0, 2);
    out.push_back(pose);
  }
  return out;
}

SceneEvalReport evaluate_whole_clip(const std::vector<TrajectoryFrame>& trajectory, const GroundTruth& truth,
                                    const std::string& source, const std::string& source_kind,
                                    const PointCloud* static_cloud) {
  if (trajectory.size() < 3)
    throw file_error(source, "has " + std::to_string(trajectory.size()) +
                                 " observed frame(s); whole-clip scoring needs at least 3");
  SceneEvalReport r;
  r.source = source;
  r.source_kind = source_kind;
  r.ground_truth = truth.file;
  r.ground_truth_format = truth_format_name(truth.format);
  r.frames = static_cast<int>(trajectory.size());
  r.first_frame = trajectory.front().frame_index;
  r.last_frame = trajectory.back().frame_index;

  const std::vector<Eigen::Matrix4d> true_poses = match_ground_truth(truth, trajectory);
  r.up = up_axis(true_poses);
  r.truth = summarise_motion(true_poses, r.up);
  std::vector<Eigen::Matrix4d> estimate;
  for (const TrajectoryFrame& f : trajectory) estimate.push_back(f.cam_to_world);
  r.prediction = score_whole_clip(estimate, true_poses, r.up);
  r.zero_motion = score_whole_clip(zero_motion_baseline(trajectory), true_poses, r.up);
  r.constant_velocity = score_whole_clip(constant_velocity_baseline(trajectory), true_poses, r.up);

  const bool truth_has_points = truth.prediction && !truth.prediction->frames.empty() &&
                                truth.prediction->frames[0].world_points.size() == 3 * truth.prediction->pixels();
  if (!static_cloud) {
    r.notes.push_back("static cloud accuracy/completeness skipped: they need a scene folder (--scene)");
  } else if (!truth_has_points) {
    r.notes.push_back("static cloud accuracy/completeness skipped: they need a gt.npz with depth as the ground truth");
  } else {
    std::vector<int> frame_indices;
    for (const TrajectoryFrame& f : trajectory) frame_indices.push_back(f.frame_index);
    r.cloud = score_static_cloud(*static_cloud, r.prediction.alignment, *truth.prediction, frame_indices);
    if (!r.cloud.valid)
      r.notes.push_back("static cloud accuracy/completeness skipped: the scene has no static point or the ground truth no "
                        "surface pixel (conf > 0, not moving)");
  }
  return r;
}

}  // namespace lfg::metrics
