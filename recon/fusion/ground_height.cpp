#include "recon/fusion/ground_height.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numeric>
#include <random>

#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

struct Plane {
  Eigen::Vector3d normal;  // unit, towards the camera
  double height = 0;       // normal . x + height = 0 on the plane; the camera centre is `height` above it
  bool valid = false;
};

// The plane through a point with a normal, oriented up (towards the camera side), or invalid when
// the camera is not above it or the plane is tilted too far from the camera's up axis.
Plane oriented(Eigen::Vector3d normal, const Eigen::Vector3d& point, double min_up) {
  Plane p;
  const double norm = normal.norm();
  if (!(norm > 0)) return p;
  normal /= norm;
  if (-normal.y() < 0) normal = -normal;  // camera up is -y
  p.normal = normal;
  p.height = -normal.dot(point);
  p.valid = -normal.y() >= min_up && p.height > 0;
  return p;
}

std::vector<int> inliers_of(const Plane& plane, const std::vector<Eigen::Vector3d>& points, double fraction) {
  std::vector<int> out;
  const double limit = fraction * plane.height;
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    if (std::abs(plane.normal.dot(points[i]) + plane.height) < limit) out.push_back(i);
  return out;
}

// Weighted by 1 / depth^2: a model's depth error grows with depth, and the far points, which would
// otherwise tilt the plane most, are the least sure (unweighted, 1 % depth noise moved the height by
// about 1 % a frame).
struct WeightedPlane {
  Eigen::Vector3d normal, mean;  // normal unit, either way round
};
WeightedPlane weighted_plane(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& subset) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double total = 0;
  for (int i : subset) {
    const double w = 1 / points[i].squaredNorm();
    mean += w * points[i];
    total += w;
  }
  mean /= total;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : subset) scatter += (points[i] - mean) * (points[i] - mean).transpose() / points[i].squaredNorm();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  return {eig.eigenvectors().col(0), mean};  // smallest eigenvalue first
}

Plane least_squares(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& subset, double min_up) {
  const WeightedPlane p = weighted_plane(points, subset);
  return oriented(p.normal, p.mean, min_up);
}

std::vector<Eigen::Vector3d> candidates(const std::vector<float>& local_points, const uint8_t* labels, int width,
                                        int height, const std::vector<uint8_t>& keep, const GroundOptions& o) {
  const size_t n = static_cast<size_t>(width) * height;
  if (local_points.size() != 3 * n || keep.size() != n) return {};  // maps of another size: no candidates
  const int first_row = static_cast<int>(std::floor(o.lower_fraction * height));
  const auto usable = [&](size_t i) {
    const float* x = &local_points[3 * i];
    return keep[i] && std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) && x[2] > 0;
  };
  const auto gather = [&](bool road_only) {
    std::vector<size_t> pixels;
    for (int v = first_row; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const size_t i = static_cast<size_t>(v) * width + u;
        if (usable(i) && (!road_only || labels[i] == static_cast<uint8_t>(SemanticClass::Road))) pixels.push_back(i);
      }
    return pixels;
  };
  std::vector<size_t> pixels;
  if (labels) pixels = gather(true);
  if (static_cast<int>(pixels.size()) < o.min_points) pixels = gather(false);
  const size_t stride = std::max<size_t>(1, (pixels.size() + o.max_candidates - 1) / std::max(o.max_candidates, 1));
  std::vector<Eigen::Vector3d> out;
  for (size_t k = 0; k < pixels.size(); k += stride) {
    const float* x = &local_points[3 * pixels[k]];
    out.emplace_back(x[0], x[1], x[2]);
  }
  return out;
}

}  // namespace

GroundFit fit_ground(const PredictedFrame& frame, int width, int height, const std::vector<uint8_t>& keep,
                     const GroundOptions& o) {
  std::vector<uint8_t> labels;
  if (frame.has_semantics()) {
    labels.resize(static_cast<size_t>(width) * height);
    for (size_t i = 0; i < labels.size(); ++i) labels[i] = frame.label(i);
  }
  return fit_ground(frame.local_points, labels.empty() ? nullptr : labels.data(), width, height, keep, o);
}

GroundFit fit_ground(const std::vector<float>& local_points, const uint8_t* labels, int width, int height,
                     const std::vector<uint8_t>& keep, const GroundOptions& o) {
  GroundFit fit;
  const std::vector<Eigen::Vector3d> points = candidates(local_points, labels, width, height, keep, o);
  fit.candidates = static_cast<int>(points.size());
  if (fit.candidates < o.min_points) return fit;

  const double min_up = std::cos(o.max_tilt_deg * M_PI / 180);
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, fit.candidates - 1);
  Plane best;
  size_t best_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    const Plane p = oriented((b - a).cross(c - a), a, min_up);
    if (!p.valid) continue;
    const size_t count = inliers_of(p, points, o.inlier_height_fraction).size();
    if (count > best_count) best = p, best_count = count;
  }
  if (!best.valid) return fit;
  // Least squares on the inliers, twice: the refined plane's own inliers decide the second pass.
  std::vector<int> in = inliers_of(best, points, o.inlier_height_fraction);
  for (int pass = 0; pass < 2 && static_cast<int>(in.size()) >= 3; ++pass) {
    const Plane refined = least_squares(points, in, min_up);
    if (!refined.valid) break;
    best = refined;
    in = inliers_of(best, points, o.inlier_height_fraction);
  }
  fit.inliers = static_cast<int>(in.size());
  fit.normal = best.normal;
  fit.height = best.height;
  fit.ok = fit.inliers >= o.min_points && fit.inliers >= o.min_inlier_share * fit.candidates;
  return fit;
}

GroundFit fit_ground_turned(const std::vector<float>& local_points, const uint8_t* labels, int width, int height,
                            const std::vector<uint8_t>& keep, const GroundOptions& o) {
  GroundFit fit;
  const std::vector<Eigen::Vector3d> points = candidates(local_points, labels, width, height, keep, o);
  fit.candidates = fit.inliers = static_cast<int>(points.size());
  if (fit.candidates < o.min_points) return fit;
  std::vector<int> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  const WeightedPlane p = weighted_plane(points, all);
  Eigen::Vector3d normal = p.normal.dot(p.mean) > 0 ? Eigen::Vector3d(-p.normal) : p.normal;  // towards the camera
  const Eigen::Vector3d up(0, -1, 0);
  const double cos_max = std::cos(o.max_tilt_deg * M_PI / 180);
  if (normal.dot(up) < cos_max) {
    const Eigen::Vector3d side = normal - normal.dot(up) * up;
    normal = side.norm() < 1e-9 ? up : Eigen::Vector3d(up * cos_max + side.normalized() * std::sqrt(1 - cos_max * cos_max));
  }
  fit.normal = normal;
  fit.height = -normal.dot(p.mean);
  fit.ok = fit.height > 0;
  return fit;
}

}  // namespace lfg::fusion
