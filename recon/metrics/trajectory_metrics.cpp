#include "recon/metrics/trajectory_metrics.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lfg::metrics {

Eigen::Matrix4d Sim3::apply(const Eigen::Matrix4d& pose) const {
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = rotation * pose.topLeftCorner<3, 3>();
  out.topRightCorner<3, 1>() = apply(Eigen::Vector3d(pose.topRightCorner<3, 1>()));
  return out;
}

Sim3 umeyama_sim3(const std::vector<Eigen::Vector3d>& pred, const std::vector<Eigen::Vector3d>& gt, bool with_scale) {
  Sim3 sim;
  const size_t n = std::min(pred.size(), gt.size());
  if (n == 0) return sim;
  Eigen::Matrix3Xd p(3, n), g(3, n);
  for (size_t i = 0; i < n; ++i) {
    p.col(i) = pred[i];
    g.col(i) = gt[i];
  }
  const Eigen::Vector3d mp = p.rowwise().mean(), mg = g.rowwise().mean();
  const double spread = (p.colwise() - mp).squaredNorm() / n;
  if (n < 3 || spread < 1e-18) {
    sim.translation = mg - mp;
    return sim;
  }
  const Eigen::Matrix4d t = Eigen::umeyama(p, g, with_scale);
  sim.rotation = t.topLeftCorner<3, 3>();
  sim.scale = std::cbrt(sim.rotation.determinant());  // umeyama returns s R in the top-left block
  sim.rotation /= sim.scale;
  sim.translation = t.topRightCorner<3, 1>();
  return sim;
}

double rotation_angle_deg(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d skew(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(skew.norm() / 2, (r.trace() - 1) / 2) * 180.0 / M_PI;
}

RelativeError relative_pose_error(const Eigen::Matrix4d& gt_i, const Eigen::Matrix4d& gt_j, const Eigen::Matrix4d& pred_i,
                                  const Eigen::Matrix4d& pred_j) {
  const Eigen::Matrix4d e = (gt_i.inverse() * gt_j).inverse() * (pred_i.inverse() * pred_j);
  RelativeError r;
  r.translation = e.topRightCorner<3, 1>().norm();
  r.rotation_deg = rotation_angle_deg(e.topLeftCorner<3, 3>());
  return r;
}

void TrajectoryAccumulator::add_residual(const Eigen::Vector3d& gt_centre, const Eigen::Vector3d& aligned_centre) {
  squared_ += (gt_centre - aligned_centre).squaredNorm();
  ++frames_;
}

void TrajectoryAccumulator::add_pair(const RelativeError& e) {
  rot_ += e.rotation_deg;
  trans_ += e.translation;
  ++pairs_;
}

TrajectoryScores TrajectoryAccumulator::scores() const {
  TrajectoryScores s;
  s.frames = frames_;
  s.pairs = pairs_;
  if (frames_ == 0) return s;
  s.valid = true;
  s.ate = std::sqrt(squared_ / frames_);
  if (pairs_ > 0) {
    s.rpe_rot_deg = rot_ / pairs_;
    s.rpe_trans = trans_ / pairs_;
  }
  return s;
}

}  // namespace lfg::metrics
