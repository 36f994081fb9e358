#pragma once
// Camera trajectory metrics: ATE after a Sim(3) Umeyama alignment of camera centres, and relative
// pose errors (RPE) between consecutive frames, rotation in degrees and translation in ground-truth
// units, as defined in the evaluation notes.
#include <Eigen/Core>
#include <vector>

namespace lfg::metrics {

struct Sim3 {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  // Aligned camera-to-world pose: R' = R Ri, c' = s R ci + t.
  Eigen::Matrix4d apply(const Eigen::Matrix4d& pose) const;
};

// Least-squares similarity mapping `pred` points onto `gt` (Umeyama 1991); with WITH_SCALE false, the
// rigid motion alone (scale 1: the estimate's own units must be the truth's). With fewer than 3
// points, or all predicted points equal, it falls back to a translation of the means.
Sim3 umeyama_sim3(const std::vector<Eigen::Vector3d>& pred, const std::vector<Eigen::Vector3d>& gt, bool with_scale = true);

// Rotation angle of a 3x3 rotation in degrees, atan2(sin, cos) with sin from the skew part and cos from
// the trace: exact for small angles, where acos of the trace alone loses half the digits (float poses
// would read 0.001 degrees as 0.006).
double rotation_angle_deg(const Eigen::Matrix3d& rotation);

// Relative pose error of one consecutive pair: E = (G_i^-1 G_j)^-1 (P_i^-1 P_j).
struct RelativeError {
  double rotation_deg = 0, translation = 0;
};
RelativeError relative_pose_error(const Eigen::Matrix4d& gt_i, const Eigen::Matrix4d& gt_j, const Eigen::Matrix4d& pred_i,
                                  const Eigen::Matrix4d& pred_j);

struct TrajectoryScores {
  bool valid = false;
  double ate = 0;          // RMSE of aligned camera centres
  double rpe_rot_deg = 0;  // mean over consecutive pairs
  double rpe_trans = 0;    // mean over consecutive pairs
  int frames = 0, pairs = 0;
};

class TrajectoryAccumulator {
 public:
  void add_residual(const Eigen::Vector3d& gt_centre, const Eigen::Vector3d& aligned_centre);
  void add_pair(const RelativeError& e);
  TrajectoryScores scores() const;

 private:
  double squared_ = 0, rot_ = 0, trans_ = 0;
  int frames_ = 0, pairs_ = 0;
};

}  // namespace lfg::metrics
