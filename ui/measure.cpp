#include "ui/measure.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "recon/instance_track.h"

namespace lfg::ui {
namespace {

constexpr uint8_t kRoadClass = 0;  // recon/semantics.h's order
constexpr double kPi = 3.14159265358979323846;

struct Plane {
  Eigen::Vector3d point, normal;
};

// The least-squares plane of POINTS (the normal: the direction of least spread), its normal towards UP.
Plane fit_plane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const auto& p : points) spread += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(spread);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);  // eigenvalues ascending
  if (normal.dot(up) < 0) normal = -normal;
  return {centre, normal};
}

// The speed (units per second) of the object END lies on, at the time it was picked, when it has a track.
std::optional<double> object_speed(const Scene4D& scene, const MeasureEnd& end) {
  if (end.instance < 0 || end.instance >= static_cast<int>(scene.instances.size())) return std::nullopt;
  return speed_at(instance_track(scene.instances[end.instance]), end.time);
}

// Three significant digits, at least two decimals below 10 ("1.50", "12.3", "120").
std::string number(double x) {
  char text[32];
  const double magnitude = std::abs(x);
  std::snprintf(text, sizeof text, magnitude < 10 ? "%.2f" : magnitude < 100 ? "%.1f" : "%.0f", x);
  return text;
}

}  // namespace

Eigen::Vector3f scene_up(const Scene4D& scene) {
  Eigen::Vector3f up = Eigen::Vector3f::Zero();
  for (const SceneCamera& cam : scene.cameras)
    if (!cam.is_future) up -= cam.cam_to_world.block<3, 1>(0, 1);
  return up.norm() > 1e-6f ? Eigen::Vector3f(up.normalized()) : Eigen::Vector3f(0, -1, 0);
}

std::optional<RoadPatch> road_under(const Scene4D& scene, const Eigen::Vector3f& p, const Eigen::Vector3f& up,
                                    const RoadFitOptions& options) {
  const PointCloud& cloud = scene.static_cloud;
  const Eigen::Vector3d u = up.cast<double>().normalized(), at = p.cast<double>();
  // Road points by their distance from P along the ground.
  std::vector<std::pair<double, size_t>> road;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (i >= cloud.label.size() || cloud.label[i] != kRoadClass) continue;
    const Eigen::Vector3d d = cloud.position[i].cast<double>() - at;
    road.push_back({(d - d.dot(u) * u).norm(), i});
  }
  const size_t nearest = std::min(road.size(), static_cast<size_t>(std::max(options.neighbours, 1)));
  if (nearest < static_cast<size_t>(options.min_support) || nearest == 0) return std::nullopt;
  std::nth_element(road.begin(), road.begin() + (nearest - 1), road.end());
  const double reach = std::max(road[nearest - 1].first, static_cast<double>(options.radius_voxels) * scene.voxel_size);
  road.erase(std::partition(road.begin(), road.end(), [reach](const auto& r) { return r.first <= reach; }), road.end());

  std::vector<Eigen::Vector3d> points;
  for (const auto& r : road) points.push_back(cloud.position[r.second].cast<double>());
  Plane plane = fit_plane(points, u);
  // Again on the inliers: within 3 robust deviations (1.4826 median absolute residuals) of the first fit.
  std::vector<double> residual;
  for (const auto& q : points) residual.push_back(std::abs(plane.normal.dot(q - plane.point)));
  std::vector<double> sorted = residual;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 3 * 1.4826 * sorted[sorted.size() / 2];
  std::vector<Eigen::Vector3d> inliers;
  float radius = 0;
  for (size_t k = 0; k < points.size(); ++k)
    if (residual[k] <= limit) {
      inliers.push_back(points[k]);
      radius = std::max(radius, static_cast<float>(road[k].first));
    }
  if (inliers.size() < static_cast<size_t>(options.min_support)) return std::nullopt;
  plane = fit_plane(inliers, u);
  if (std::acos(std::clamp(plane.normal.dot(u), -1.0, 1.0)) > options.max_tilt_deg * kPi / 180) return std::nullopt;
  return RoadPatch{plane.point.cast<float>(), plane.normal.cast<float>(), static_cast<int>(inliers.size()), radius};
}

float height_above(const RoadPatch& road, const Eigen::Vector3f& p) { return road.normal.dot(p - road.point); }

Eigen::Vector3f foot_on(const RoadPatch& road, const Eigen::Vector3f& p) {
  return p - height_above(road, p) * road.normal;
}

Measurement measure_between(const Scene4D& scene, const MeasureEnd& a, const MeasureEnd& b) {
  Measurement m;
  m.kind = MeasureKind::TwoPoints;
  m.a = a;
  m.b = b;
  const Eigen::Vector3d d = (b.position - a.position).cast<double>(), up = scene_up(scene).cast<double>();
  m.distance = d.norm();
  m.rise = d.dot(up);
  m.along_ground = (d - m.rise * up).norm();
  m.speed_a = object_speed(scene, a);
  m.speed_b = object_speed(scene, b);
  if (a.time != b.time && (a.moving || b.moving)) m.pace = m.distance / std::abs(b.time - a.time);
  return m;
}

std::optional<Measurement> measure_to_road(const Scene4D& scene, const MeasureEnd& a, const RoadFitOptions& options) {
  const std::optional<RoadPatch> road = road_under(scene, a.position, scene_up(scene), options);
  if (!road) return std::nullopt;
  Measurement m;
  m.kind = MeasureKind::PointToRoad;
  m.a = a;
  m.b = {foot_on(*road, a.position), a.time, -1, false};
  m.rise = height_above(*road, a.position);
  m.distance = std::abs(m.rise);
  m.speed_a = object_speed(scene, a);
  return m;
}

std::string length_text(double units, const Scene4D& scene) {
  return scene.metric() ? number(units * scene.metres_per_unit) + " m" : number(units) + " units";
}

std::string speed_text(double units_per_second, const Scene4D& scene) {
  return scene.metric() ? number(units_per_second * scene.metres_per_unit * 3.6) + " km/h"
                        : number(units_per_second) + " units/s";
}

std::string measurement_label(const Measurement& m, const Scene4D& scene) {
  if (m.kind == MeasureKind::PointToRoad)
    return length_text(std::abs(m.rise), scene) + (m.rise >= 0 ? " above the road" : " below the road");
  return length_text(m.distance, scene);
}

std::string measurement_text(const Measurement& m, const Scene4D& scene) {
  std::string text = measurement_label(m, scene);
  if (m.kind == MeasureKind::TwoPoints)
    text += ": " + length_text(m.along_ground, scene) + " along the ground, rise " + length_text(m.rise, scene);
  // The moving objects at the ends, each with its speed where it was picked (and when, if the ends were
  // picked at different times; one object picked twice at one time is said once).
  const bool apart = m.a.time != m.b.time;
  const auto object = [&](const MeasureEnd& end, double speed) {
    return "; object " + std::to_string(end.instance) + " at " + speed_text(speed, scene) +
           (apart ? " (" + number(end.time) + " s)" : "");
  };
  if (m.speed_a) text += object(m.a, *m.speed_a);
  if (m.speed_b && (m.b.instance != m.a.instance || apart)) text += object(m.b, *m.speed_b);
  if (m.pace) text += "; " + number(std::abs(m.b.time - m.a.time)) + " s apart: " + speed_text(*m.pace, scene);
  return text;
}

}  // namespace lfg::ui
