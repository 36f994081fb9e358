#include "recon/pose/window_pose_solver.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace lfg::pose {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Pose parameters: angle-axis (3) then translation (3) of the map reference camera -> camera k.
using PoseParams = std::array<double, 6>;

PoseParams to_params(const Eigen::Isometry3d& cam_to_ref) {
  const Eigen::Isometry3d ref_to_cam = cam_to_ref.inverse();
  const Eigen::AngleAxisd aa(ref_to_cam.rotation());
  const Eigen::Vector3d w = aa.axis() * aa.angle();
  const Eigen::Vector3d t = ref_to_cam.translation();
  return {w.x(), w.y(), w.z(), t.x(), t.y(), t.z()};
}

Eigen::Isometry3d from_params(const PoseParams& p) {
  const Eigen::Vector3d w(p[0], p[1], p[2]);
  Eigen::Isometry3d ref_to_cam = Eigen::Isometry3d::Identity();
  if (w.norm() > 0) ref_to_cam.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  ref_to_cam.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
  return ref_to_cam.inverse();
}

template <typename T>
void transform_point(const T* pose, const Eigen::Vector3d& ray, const T* log_depth, T* camera) {
  const T depth = ceres::exp(log_depth[0]);
  const T ref[3] = {T(ray.x()) * depth, T(ray.y()) * depth, T(ray.z()) * depth};
  ceres::AngleAxisRotatePoint(pose, ref, camera);
  for (int i = 0; i < 3; ++i) camera[i] += pose[3 + i];
}

struct Reprojection {
  Eigen::Vector3d ray;  // K^-1 (u0, v0, 1) of the track in the reference frame
  Eigen::Vector2d observed;
  Intrinsics K;
  template <typename T>
  bool operator()(const T* pose, const T* log_depth, T* residual) const {
    T p[3];
    transform_point(pose, ray, log_depth, p);
    if (p[2] <= T(1e-9)) return false;  // behind the camera: reject the step
    residual[0] = T(K.fx) * p[0] / p[2] + T(K.cx) - T(observed.x());
    residual[1] = T(K.fy) * p[1] / p[2] + T(K.cy) - T(observed.y());
    return true;
  }
};

// The model's depth of the track in the reference frame, as a prior on log depth, up to the frame's
// depth tilt (a log-depth gradient across the image, tilt . (x, y) at normalised image position x, y).
struct ReferenceDepthPrior {
  Eigen::Vector2d at;
  double log_model, sigma;
  template <typename T>
  bool operator()(const T* log_depth, const T* tilt, T* residual) const {
    residual[0] = (log_depth[0] - T(log_model) - tilt[0] * T(at.x()) - tilt[1] * T(at.y())) / T(sigma);
    return true;
  }
};

// The model's depth of the track in frame k, up to that frame's depth scale and tilt.
struct FrameDepthPrior {
  Eigen::Vector3d ray;
  Eigen::Vector2d at;  // the track's normalised image position in frame k
  double log_model, sigma;
  template <typename T>
  bool operator()(const T* pose, const T* log_depth, const T* log_scale, const T* tilt, T* residual) const {
    T p[3];
    transform_point(pose, ray, log_depth, p);
    if (p[2] <= T(1e-9)) return false;
    residual[0] =
        (ceres::log(p[2]) - log_scale[0] - T(log_model) - tilt[0] * T(at.x()) - tilt[1] * T(at.y())) / T(sigma);
    return true;
  }
};

// How far a frame's depth tilt may go: a Gaussian prior of scale `sigma` on each component.
struct TiltPrior {
  double sigma;
  template <typename T>
  bool operator()(const T* tilt, T* residual) const {
    residual[0] = tilt[0] / T(sigma);
    residual[1] = tilt[1] / T(sigma);
    return true;
  }
};

// A road vehicle travels along its heading: between two frames its camera moves along the chord of
// its turn, which runs along the mean of the two cameras' viewing directions. The prior is on the
// chord's sideways part (along the mean of the two cameras' x axes) as a fraction of its length, so a
// camera pitched on its mount is not penalised; `sigma` is the sine of the allowed angle.
struct HeadingPrior {
  double sigma;
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    const T to_ref[3] = {-pose[0], -pose[1], -pose[2]};  // camera k -> reference rotation
    T rt[3];
    ceres::AngleAxisRotatePoint(to_ref, pose + 3, rt);  // camera k's centre in the reference is -rt
    const T x_axis[3] = {T(1), T(0), T(0)};
    T x_k[3];
    ceres::AngleAxisRotatePoint(to_ref, x_axis, x_k);
    const T side[3] = {T(1) + x_k[0], x_k[1], x_k[2]};
    const T side_norm = ceres::sqrt(side[0] * side[0] + side[1] * side[1] + side[2] * side[2]);
    const T length = ceres::sqrt(rt[0] * rt[0] + rt[1] * rt[1] + rt[2] * rt[2] + T(1e-12));
    residual[0] = (rt[0] * side[0] + rt[1] * side[1] + rt[2] * side[2]) / (side_norm * length * T(sigma));
    return true;
  }
};

struct Lifted {
  int track;
  Eigen::Vector3d ray;
  double log_depth;
};

double reprojection_error(const Intrinsics& K, const PoseParams& pose, const Eigen::Vector3d& ray, double log_depth,
                          const Eigen::Vector2d& observed) {
  Reprojection r{ray, observed, K};
  double res[2];
  if (!r(pose.data(), &log_depth, res)) return std::numeric_limits<double>::infinity();
  return std::hypot(res[0], res[1]);
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Solution {
  std::vector<PoseParams> pose;
  std::vector<double> log_depth, log_scale;
  std::vector<std::array<double, 2>> tilt;  // per frame: the model's log-depth gradient across the image
  double median_error = kNaN;
  int inliers = 0;
};

// Bundle adjustment over track depths and frame scales, and over the poses unless `poses_fixed`.
Solution adjust(const std::vector<Track>& tracks, const std::vector<DepthMap>& depth, const Intrinsics& K,
                const std::vector<Lifted>& lifted, std::vector<PoseParams> pose, bool poses_fixed,
                const std::vector<bool>& solvable, const SolverOptions& o) {
  const size_t frames = depth.size();
  Solution s;
  s.pose = std::move(pose);
  s.log_scale.assign(frames, 0.0);
  s.tilt.assign(frames, {0.0, 0.0});
  s.log_depth.resize(lifted.size());
  for (size_t j = 0; j < lifted.size(); ++j) s.log_depth[j] = lifted[j].log_depth;

  ceres::Problem problem;
  for (size_t j = 0; j < lifted.size(); ++j) {
    const Track& t = tracks[lifted[j].track];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReferenceDepthPrior, 1, 1, 2>(new ReferenceDepthPrior{
                                 lifted[j].ray.head<2>(), lifted[j].log_depth, o.depth_prior_sigma}),
                             new ceres::CauchyLoss(1.0), &s.log_depth[j], s.tilt[0].data());
    for (size_t f = 1; f < frames; ++f) {
      if (!t.seen[f] || !solvable[f]) continue;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 2, 6, 1>(
                                   new Reprojection{lifted[j].ray, t.pixel[f], K}),
                               new ceres::HuberLoss(o.huber_pixels), s.pose[f].data(), &s.log_depth[j]);
      const double d = depth[f].at(t.pixel[f]);
      const Eigen::Vector2d at((t.pixel[f].x() - K.cx) / K.fx, (t.pixel[f].y() - K.cy) / K.fy);
      if (std::isfinite(d))
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FrameDepthPrior, 1, 6, 1, 1, 2>(
                                     new FrameDepthPrior{lifted[j].ray, at, std::log(d), o.depth_prior_sigma}),
                                 new ceres::CauchyLoss(1.0), s.pose[f].data(), &s.log_depth[j], &s.log_scale[f],
                                 s.tilt[f].data());
    }
  }
  for (size_t f = 0; f < frames; ++f) {
    if (!problem.HasParameterBlock(s.tilt[f].data())) continue;
    if (o.depth_tilt_sigma > 0)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TiltPrior, 2, 2>(new TiltPrior{o.depth_tilt_sigma}),
                               nullptr, s.tilt[f].data());
    else
      problem.SetParameterBlockConstant(s.tilt[f].data());
  }
  for (size_t f = 1; f < frames; ++f) {
    if (!problem.HasParameterBlock(s.pose[f].data())) continue;
    if (o.heading_sigma_deg > 0 && !poses_fixed)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HeadingPrior, 1, 6>(
                                   new HeadingPrior{std::sin(o.heading_sigma_deg * M_PI / 180)}),
                               nullptr, s.pose[f].data());
    if (poses_fixed) problem.SetParameterBlockConstant(s.pose[f].data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = o.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  std::vector<double> errors;
  for (size_t j = 0; j < lifted.size(); ++j) {
    const Track& t = tracks[lifted[j].track];
    for (size_t f = 1; f < frames; ++f) {
      if (!t.seen[f] || !solvable[f]) continue;
      const double e = reprojection_error(K, s.pose[f], lifted[j].ray, s.log_depth[j], t.pixel[f]);
      errors.push_back(e);
      s.inliers += e < o.inlier_pixels;
    }
  }
  s.median_error = median(errors);
  return s;
}

// Tracks of frame f within `pixels` of their reprojection from the reference depth under `pose`.
int count_inliers(const std::vector<Track>& tracks, const std::vector<Lifted>& lifted, size_t f, const Intrinsics& K,
                  const PoseParams& pose, double pixels) {
  int n = 0;
  for (const Lifted& l : lifted)
    if (tracks[l.track].seen[f]) n += reprojection_error(K, pose, l.ray, l.log_depth, tracks[l.track].pixel[f]) < pixels;
  return n;
}

// PnP with RANSAC for frame f from the tracks lifted with the reference depth. `pose` is replaced
// only when PnP explains more tracks than it does (false otherwise, or with too few tracks).
bool solve_pnp(const std::vector<Track>& tracks, const std::vector<Lifted>& lifted, size_t f, const Intrinsics& K,
               const SolverOptions& o, PoseParams& pose) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Lifted& l : lifted) {
    const Track& t = tracks[l.track];
    if (!t.seen[f]) continue;
    const Eigen::Vector3d x = l.ray * std::exp(l.log_depth);
    object.emplace_back(x.x(), x.y(), x.z());
    image.emplace_back(t.pixel[f].x(), t.pixel[f].y());
  }
  if (static_cast<int>(object.size()) < o.min_tracks) return false;
  const cv::Matx33d camera(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, camera, cv::noArray(), rvec, tvec, false, o.ransac_iterations,
                          static_cast<float>(o.ransac_pixels), 0.999, inliers, cv::SOLVEPNP_SQPNP))
    return false;
  if (static_cast<int>(inliers.size()) < o.min_tracks) return false;
  PoseParams solved;
  for (int i = 0; i < 3; ++i) {
    solved[i] = rvec.at<double>(i);
    solved[3 + i] = tvec.at<double>(i);
  }
  if (count_inliers(tracks, lifted, f, K, solved, o.ransac_pixels) <= count_inliers(tracks, lifted, f, K, pose, o.ransac_pixels))
    return false;
  pose = solved;
  return true;
}

}  // namespace

double DepthMap::at(const Eigen::Vector2d& pixel) const {
  const double x = pixel.x(), y = pixel.y();
  if (!(x >= 0 && y >= 0 && x <= width - 1 && y <= height - 1)) return kNaN;
  const int x0 = std::min(static_cast<int>(x), width - 2 < 0 ? 0 : width - 2);
  const int y0 = std::min(static_cast<int>(y), height - 2 < 0 ? 0 : height - 2);
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const double ax = x - x0, ay = y - y0;
  auto v = [&](int xx, int yy) { return static_cast<double>(values[(static_cast<size_t>(yy) * width + xx) * stride]); };
  const double d00 = v(x0, y0), d10 = v(x1, y0), d01 = v(x0, y1), d11 = v(x1, y1);
  for (double d : {d00, d10, d01, d11})
    if (!(d > 0) || !std::isfinite(d)) return kNaN;
  // Corners sit on object outlines, where interpolating across a depth step gives a point on neither
  // surface: no depth there.
  const auto [lo, hi] = std::minmax({d00, d10, d01, d11});
  if (hi > max_step * lo) return kNaN;
  return (1 - ay) * ((1 - ax) * d00 + ax * d10) + ay * ((1 - ax) * d01 + ax * d11);
}

WindowPoses solve_window_poses(const std::vector<Track>& tracks, const std::vector<DepthMap>& depth, const Intrinsics& K,
                               const std::vector<Eigen::Isometry3d>& initial, const SolverOptions& o) {
  const size_t frames = depth.size();
  WindowPoses out;
  out.cam_to_ref.assign(frames, Eigen::Isometry3d::Identity());
  for (size_t f = 1; f < frames && f < initial.size(); ++f) out.cam_to_ref[f] = initial[f];
  out.depth_scale.assign(frames, 1.0);
  out.depth_tilt.assign(frames, Eigen::Vector2d::Zero());
  out.error_before = out.error_after = kNaN;
  if (frames < 2 || !K.valid()) return out;

  std::vector<Lifted> lifted;
  for (size_t j = 0; j < tracks.size(); ++j) {
    const double d = depth[0].at(tracks[j].pixel[0]);
    if (!std::isfinite(d)) continue;
    const Eigen::Vector3d ray((tracks[j].pixel[0].x() - K.cx) / K.fx, (tracks[j].pixel[0].y() - K.cy) / K.fy, 1.0);
    lifted.push_back({static_cast<int>(j), ray, std::log(d)});
  }
  out.tracks = static_cast<int>(lifted.size());
  std::vector<bool> solvable(frames, false);
  for (size_t f = 1; f < frames; ++f) {
    int n = 0;
    for (const Lifted& l : lifted) n += tracks[l.track].seen[f];
    solvable[f] = n >= o.min_tracks;
    if (solvable[f]) out.observations += n;
  }
  if (std::none_of(solvable.begin() + 1, solvable.end(), [](bool b) { return b; })) return out;

  std::vector<PoseParams> initial_params(frames), start(frames);
  for (size_t f = 0; f < frames; ++f) initial_params[f] = start[f] = to_params(out.cam_to_ref[f]);
  const Solution before = adjust(tracks, depth, K, lifted, initial_params, true, solvable, o);
  for (size_t f = 1; f < frames; ++f)
    if (solvable[f]) solve_pnp(tracks, lifted, f, K, o, start[f]);
  const Solution after = adjust(tracks, depth, K, lifted, start, false, solvable, o);

  out.error_before = before.median_error;
  out.error_after = after.median_error;
  out.inliers = after.inliers;
  for (size_t f = 1; f < frames; ++f) {
    if (!solvable[f]) continue;
    out.cam_to_ref[f] = from_params(after.pose[f]);
    out.depth_scale[f] = std::exp(after.log_scale[f]);
  }
  for (size_t f = 0; f < frames; ++f)
    if (f == 0 || solvable[f]) out.depth_tilt[f] = Eigen::Vector2d(after.tilt[f][0], after.tilt[f][1]);
  return out;
}

}  // namespace lfg::pose
