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

FrameRoad frame_road(const std::vector<float>& local_points, const uint8_t* classes, int width, int height,
                     const GroundOptions& ground) {
  constexpr uint8_t kRoad = static_cast<uint8_t>(SemanticClass::Road);
  const size_t n = static_cast<size_t>(width) * height;
  FrameRoad road;
  if (local_points.size() != 3 * n) return road;
  std::vector<float> road_depths;
  for (size_t i = 0; i < n; ++i) {
    const float z = local_points[i * 3 + 2];
    if (std::isfinite(z) && z > 0 && classes[i] == kRoad) road_depths.push_back(z);
  }
  if (road_depths.empty()) return road;
  road.median_depth = median(road_depths);
  // The plane from the nearer half of the road, where the model's depth is closest to right: fitted to
  // all of it, the squeezed far road tilts the plane, and the far road's depth swings with the tilt.
  std::vector<uint8_t> nearer(n);
  for (size_t i = 0; i < n; ++i) {
    const float z = local_points[i * 3 + 2];
    nearer[i] = std::isfinite(z) && z > 0 && classes[i] == kRoad && z <= road.median_depth;
  }
  road.plane = fit_ground(local_points, classes, width, height, nearer, ground);
  // A road the model made a wall is pulled back to a road: without that, a student that made its road
  // a wall had no target left to undo it (lfg-street-8's first run: LiDAR AbsRel 0.290 -> 0.507 by step
  // 600), and a new student's road none at all.
  if (!road.plane.ok) road.plane = fit_ground_turned(local_points, classes, width, height, nearer, ground);
  return road;
}

std::vector<float> road_depth_targets(const std::vector<float>& local_points, const uint8_t* classes, int width,
                                      int height, const RoadDepthOptions& o) {
  constexpr uint8_t kRoad = static_cast<uint8_t>(SemanticClass::Road);
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<float> target(n, 0.0f);
  const FrameRoad road = frame_road(local_points, classes, width, height, o.ground);
  const GroundFit& fit = road.plane;
  if (!fit.ok) return target;
  // The model's own rays, not the clip's camera: its points are moved along them. A road pixel's ray is
  // its point's direction; a foot's (between pixel centres) that of the pinhole fitted to them.
  const Intrinsics rays = fit_intrinsics(local_points, width, height);
  if (!rays.valid()) return target;
  std::vector<float> depth(n);
  for (size_t i = 0; i < n; ++i) depth[i] = local_points[i * 3 + 2];
  const RoadPlane plane{fit.normal.cast<float>(), static_cast<float>(fit.height)};
  const double cap = o.max_depth_over_median * road.median_depth;
  for (size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(depth[i]) && depth[i] > 0) || classes[i] != kRoad) continue;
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
