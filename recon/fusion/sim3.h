#pragma once
// Similarity transforms (scale, rotation, translation) and their robust fit to point
// correspondences: the tool that places each prediction window in the world frame (each window is
// only defined up to Sim(3)) and, with the scale fixed to 1, the rigid (Kabsch) fit of moving objects.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lfg::fusion {

struct Sim3 {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  Sim3 operator*(const Sim3& b) const;  // this after b
  Sim3 inverse() const;
  Eigen::Matrix4f matrix() const;       // [s R | t; 0 0 0 1]
  static Sim3 from_matrix(const Eigen::Matrix4f& m);  // inverse of matrix(): s = cube root of det
  // A camera-to-world pose moved by this similarity: rotation R*Rc, centre s*R*c + t (the camera stays
  // rigid; its local points scale by s).
  Eigen::Matrix4f apply_to_pose(const Eigen::Matrix4f& cam_to_world) const;
};

// Weighted Umeyama (evaluation.md §2 with weights): minimises sum w_i |s R src_i + t - dst_i|^2.
// with_scale = false gives the rigid Kabsch/Procrustes fit. Returns false when the points are
// degenerate (fewer than 3, all weights zero, or collinear so the rotation is undetermined).
bool umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
             const std::vector<double>* weights, bool with_scale, Sim3& out);

struct RobustFitOptions {
  bool with_scale = true;
  int ransac_iterations = 96;   // minimal 3-point hypotheses; 0 starts IRLS from the weighted fit
  int ransac_points = 2000;     // subsample scored per hypothesis
  double inlier_rtol = 0.05;    // RANSAC inlier: residual below this fraction of the point's depth
  int irls_iterations = 12;
  uint64_t seed = 1;
};

struct RobustFitResult {
  bool ok = false;
  Sim3 transform;
  double residual = 0;  // robust RMS of |s R src + t - dst| (Cauchy-weighted), dst units
  int correspondences = 0;
  int inliers = 0;      // residual below inlier_rtol * depth after the final iteration
};

// Robust Sim(3) (or SE(3)) fit: RANSAC on minimal samples, then IRLS with Cauchy weights on the
// residual relative to `depth` (the distance of dst from its camera, so far points, whose errors grow
// with depth, do not dominate), each correspondence further weighted by `weights` (confidence).
RobustFitResult fit_sim3_robust(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                const std::vector<double>& weights, const std::vector<double>& depth,
                                const RobustFitOptions& options = {});

}  // namespace lfg::fusion
