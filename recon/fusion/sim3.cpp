#include "recon/fusion/sim3.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <random>

namespace lfg::fusion {

Sim3 Sim3::operator*(const Sim3& b) const {
  Sim3 c;
  c.scale = scale * b.scale;
  c.rotation = rotation * b.rotation;
  c.translation = scale * (rotation * b.translation) + translation;
  return c;
}

Sim3 Sim3::inverse() const {
  Sim3 c;
  c.scale = 1 / scale;
  c.rotation = rotation.transpose();
  c.translation = -(c.scale * (c.rotation * translation));
  return c;
}

Eigen::Matrix4f Sim3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m.cast<float>();
}

Sim3 Sim3::from_matrix(const Eigen::Matrix4f& m) {
  Sim3 s;
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>().cast<double>();
  s.scale = std::cbrt(a.determinant());
  s.rotation = a / s.scale;
  s.translation = m.topRightCorner<3, 1>().cast<double>();
  return s;
}

Eigen::Matrix4f Sim3::apply_to_pose(const Eigen::Matrix4f& cam_to_world) const {
  const Eigen::Matrix4d p = cam_to_world.cast<double>();
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = rotation * p.topLeftCorner<3, 3>();
  out.topRightCorner<3, 1>() = (*this)(p.topRightCorner<3, 1>());
  return out.cast<float>();
}

bool umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
             const std::vector<double>* weights, bool with_scale, Sim3& out) {
  const size_t n = src.size();
  if (n < 3 || dst.size() != n) return false;
  double wsum = 0;
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const double w = weights ? (*weights)[i] : 1.0;
    wsum += w;
    mu_s += w * src[i];
    mu_d += w * dst[i];
  }
  if (!(wsum > 0)) return false;
  mu_s /= wsum;
  mu_d /= wsum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_s = 0;
  for (size_t i = 0; i < n; ++i) {
    const double w = weights ? (*weights)[i] : 1.0;
    const Eigen::Vector3d a = src[i] - mu_s;
    cov.noalias() += w * (dst[i] - mu_d) * a.transpose();
    var_s += w * a.squaredNorm();
  }
  cov /= wsum;
  var_s /= wsum;
  if (!(var_s > 0)) return false;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > 1e-12 * std::max(d(0), 1e-300))) return false;  // collinear: rotation about the line is free
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
  out.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  out.scale = with_scale ? (d.asDiagonal() * s).trace() / var_s : 1.0;
  if (!(out.scale > 0) || !std::isfinite(out.scale)) return false;
  out.translation = mu_d - out.scale * (out.rotation * mu_s);
  return true;
}

namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Best minimal-sample hypothesis by confidence-weighted inlier count on a subsample. The hypotheses are
// drawn in order, scored on every core (each score is its own sum, in the subset's order), and the first
// best in drawing order wins: the same answer as scoring them one by one.
bool ransac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
            const std::vector<double>& weights, const std::vector<double>& depth, const RobustFitOptions& o,
            Sim3& best) {
  const size_t n = src.size();
  std::mt19937_64 rng(o.seed);
  std::vector<size_t> subset;
  const size_t m = std::min<size_t>(n, static_cast<size_t>(std::max(o.ransac_points, 3)));
  const size_t step = std::max<size_t>(1, n / m);
  for (size_t i = 0; i < n && subset.size() < m; i += step) subset.push_back(i);
  std::uniform_int_distribution<size_t> pick(0, subset.size() - 1);
  const int iterations = std::max(0, o.ransac_iterations);
  std::vector<Sim3> hypotheses(iterations);
  std::vector<uint8_t> valid(iterations, 0);
  std::vector<Eigen::Vector3d> a(3), b(3);
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < 3; ++k) {
      const size_t i = subset[pick(rng)];
      a[k] = src[i];
      b[k] = dst[i];
    }
    valid[it] = umeyama(a, b, nullptr, o.with_scale, hypotheses[it]);
  }
  std::vector<double> scores(iterations, -1);
  cv::parallel_for_(cv::Range(0, iterations), [&](const cv::Range& range) {
    for (int it = range.start; it < range.end; ++it) {
      if (!valid[it]) continue;
      const Sim3& h = hypotheses[it];
      double score = 0;
      for (size_t i : subset)
        if ((h(src[i]) - dst[i]).norm() < o.inlier_rtol * depth[i]) score += weights[i];
      scores[it] = score;
    }
  });
  double best_score = -1;
  for (int it = 0; it < iterations; ++it)
    if (valid[it] && scores[it] > best_score) {
      best_score = scores[it];
      best = hypotheses[it];
    }
  return best_score > 0;
}

}  // namespace

RobustFitResult fit_sim3_robust(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                const std::vector<double>& weights, const std::vector<double>& depth,
                                const RobustFitOptions& o) {
  RobustFitResult result;
  const size_t n = src.size();
  result.correspondences = static_cast<int>(n);
  if (n < 3) return result;
  std::vector<double> inv_depth2(n);
  for (size_t i = 0; i < n; ++i) inv_depth2[i] = 1.0 / std::max(depth[i] * depth[i], 1e-12);

  Sim3 t;
  bool have = o.ransac_iterations > 0 && ransac(src, dst, weights, depth, o, t);
  if (!have) {
    std::vector<double> w(n);
    for (size_t i = 0; i < n; ++i) w[i] = weights[i] * inv_depth2[i];
    if (!umeyama(src, dst, &w, o.with_scale, t)) return result;
  }

  // IRLS: Cauchy weights on relative residuals with a scale from their median (robust up to ~50 %).
  std::vector<double> rel(n), w(n), cauchy(n);
  auto weigh = [&] {
    for (size_t i = 0; i < n; ++i) rel[i] = (t(src[i]) - dst[i]).norm() / std::max(depth[i], 1e-12);
    const double sigma = std::max(1.4826 * median_of(rel), 1e-9);
    const double c = 2.3849 * sigma;
    for (size_t i = 0; i < n; ++i) {
      const double u = rel[i] / c;
      cauchy[i] = 1 / (1 + u * u);
      w[i] = weights[i] * cauchy[i] * inv_depth2[i];
    }
  };
  for (int it = 0; it < o.irls_iterations; ++it) {
    weigh();
    Sim3 next;
    if (!umeyama(src, dst, &w, o.with_scale, next)) break;
    const double change = (next.translation - t.translation).norm() + (next.rotation - t.rotation).norm() +
                          std::abs(next.scale - t.scale);
    t = next;
    if (change < 1e-10) break;
  }
  weigh();
  double num = 0, den = 0;
  int inliers = 0;
  for (size_t i = 0; i < n; ++i) {
    const double cw = weights[i] * cauchy[i];
    num += cw * (t(src[i]) - dst[i]).squaredNorm();
    den += cw;
    inliers += rel[i] < o.inlier_rtol;
  }
  result.ok = true;
  result.transform = t;
  result.residual = den > 0 ? std::sqrt(num / den) : 0;
  result.inliers = inliers;
  return result;
}

}  // namespace lfg::fusion
