#include "recon/fusion/road_depth.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "recon/fusion/object_regions.h"
#include "recon/fusion/road_contact_depth.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

// Moves pixel I along its ray to depth Z.
void set_depth(PredictedFrame& f, size_t i, float z) {
  const float old = f.local_points[i * 3 + 2];
  for (int c = 0; c < 3; ++c) f.local_points[i * 3 + c] *= z / old;
}

float median(std::vector<float> v) {
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The plane where RANSAC finds none within the tilt (a road the model made a wall, which is a plane
// too): the least-squares plane of the nearer road, its normal turned to within MAX_TILT_DEG of the
// camera's up axis and its height the median of the points' along it, so the wall is pulled back to a
// road. Without it a student that made its road a wall had no target left to undo it (lfg-street-8's
// first run: LiDAR AbsRel 0.290 -> 0.507 by step 600), and a new student's road none at all.
GroundFit turned_plane(const std::vector<float>& local_points, const std::vector<uint8_t>& nearer,
                       const GroundOptions& o) {
  GroundFit fit;
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < nearer.size(); ++i)
    if (nearer[i]) points.emplace_back(local_points[i * 3], local_points[i * 3 + 1], local_points[i * 3 + 2]);
  if (static_cast<int>(points.size()) < o.min_points) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  if (normal.dot(mean) > 0) normal = -normal;  // towards the camera
  const Eigen::Vector3d up(0, -1, 0);
  const double cos_max = std::cos(o.max_tilt_deg * M_PI / 180);
  if (normal.dot(up) < cos_max) {
    const Eigen::Vector3d side = normal - normal.dot(up) * up;
    normal = side.norm() < 1e-9 ? up : Eigen::Vector3d(up * cos_max + side.normalized() * std::sqrt(1 - cos_max * cos_max));
  }
  std::vector<double> heights;
  for (const auto& p : points) heights.push_back(-normal.dot(p));
  std::nth_element(heights.begin(), heights.begin() + static_cast<long>(heights.size() / 2), heights.end());
  fit.height = heights[heights.size() / 2];
  fit.normal = normal;
  fit.candidates = fit.inliers = static_cast<int>(points.size());
  fit.ok = fit.height > 0;
  return fit;
}

}  // namespace

std::vector<float> road_depth_targets(const std::vector<float>& local_points, const uint8_t* classes, int width,
                                      int height, const RoadDepthOptions& o) {
  constexpr uint8_t kRoad = static_cast<uint8_t>(SemanticClass::Road);
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<float> target(n, 0.0f);
  if (local_points.size() != 3 * n) return target;
  std::vector<uint8_t> keep(n);
  std::vector<float> depth(n);
  std::vector<float> road_depths;
  for (size_t i = 0; i < n; ++i) {
    depth[i] = local_points[i * 3 + 2];
    keep[i] = std::isfinite(depth[i]) && depth[i] > 0;
    if (keep[i] && classes[i] == kRoad) road_depths.push_back(depth[i]);
  }
  if (road_depths.empty()) return target;
  const float road_median = median(road_depths);
  // The plane from the nearer half of the road, where the model's depth is closest to right: fitted to
  // all of it, the squeezed far road tilts the plane, and the far road's depth swings with the tilt.
  std::vector<uint8_t> nearer(n);
  for (size_t i = 0; i < n; ++i) nearer[i] = keep[i] && classes[i] == kRoad && depth[i] <= road_median;
  GroundFit fit = fit_ground(local_points, classes, width, height, nearer, o.ground);
  if (!fit.ok) fit = turned_plane(local_points, nearer, o.ground);
  // The model's own rays, not the clip's camera: its points are moved along them. A road pixel's ray is
  // its point's direction; a foot's (between pixel centres) that of the pinhole fitted to them.
  const Intrinsics rays = fit_intrinsics(local_points, width, height);
  if (!fit.ok || !rays.valid()) return target;
  const RoadPlane plane{fit.normal.cast<float>(), static_cast<float>(fit.height)};
  const double cap = o.max_depth_over_median * road_median;
  for (size_t i = 0; i < n; ++i) {
    if (!keep[i] || classes[i] != kRoad) continue;
    const Eigen::Vector3f ray = Eigen::Map<const Eigen::Vector3f>(&local_points[i * 3]) / depth[i];
    const float along = plane.normal.dot(ray);
    const float z = along < 0 ? -plane.height / along : 0.0f;
    if (z > 0 && z < cap) target[i] = z;
  }
  for (const auto& px : movable_regions(classes, depth.data(), width, height, o.depth_jump, o.min_pixels)) {
    std::vector<float> contact;
    if (road_contact_depth(px, width, height, classes, plane, rays, contact) == 0) continue;
    for (size_t p = 0; p < px.size(); ++p) target[px[p]] = contact[p];
  }
  return target;
}

RoadDepthReport apply_road_depth(Prediction& prediction, const RoadDepthOptions& options) {
  RoadDepthReport report;
  const size_t n = prediction.pixels();
  std::vector<uint8_t> classes(n);
  for (PredictedFrame& f : prediction.frames) {
    if (f.is_future || !f.has_semantics()) continue;
    ++report.frames;
    for (size_t i = 0; i < n; ++i) classes[i] = f.label(i);
    const std::vector<float> target =
        road_depth_targets(f.local_points, classes.data(), prediction.width, prediction.height, options);
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      if (!(target[i] > 0)) continue;
      set_depth(f, i, target[i]);
      changed = true;
      ++(classes[i] == static_cast<uint8_t>(SemanticClass::Road) ? report.road_pixels : report.object_pixels);
    }
    if (!changed) continue;
    update_world_points(f);
    ++report.frames_with_road;
  }
  nlohmann::json recorded = nlohmann::json::parse(prediction.options.empty() ? "{}" : prediction.options, nullptr, false);
  if (!recorded.is_object()) recorded = nlohmann::json::object();
  recorded["depth"] = "road";
  prediction.options = recorded.dump();
  return report;
}

}  // namespace lfg::fusion
