#include "recon/fusion/road_depth.h"

#include <Eigen/Core>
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
  // A road the model made a wall is pulled back to a road: without that, a student that made its road
  // a wall had no target left to undo it (lfg-street-8's first run: LiDAR AbsRel 0.290 -> 0.507 by step
  // 600), and a new student's road none at all.
  if (!fit.ok) fit = fit_ground_turned(local_points, classes, width, height, nearer, o.ground);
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
