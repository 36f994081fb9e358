#include "ui/ruler.h"

#include <algorithm>
#include <cmath>

namespace lfg::ui {
namespace {

// A unit direction across the segment DIR: flat on the road (across UP) unless the segment stands
// upright, then across the world axis it is least aligned with.
Eigen::Vector3f across(const Eigen::Vector3f& dir, const Eigen::Vector3f& up) {
  Eigen::Vector3f side = dir.cross(up);
  if (side.norm() < 0.2f) {
    Eigen::Vector3f axis = Eigen::Vector3f::Zero();
    Eigen::Index least = 0;
    dir.cwiseAbs().minCoeff(&least);
    axis[least] = 1;
    side = dir.cross(axis);
  }
  return side.normalized();
}

void add_ruler(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double metres_per_unit, const Eigen::Vector3f& up,
               float mark, render::LineLayer& lines) {
  const float length = (b - a).norm();
  if (length <= 0) return;
  const Eigen::Vector3f dir = (b - a) / length, side = across(dir, up);
  lines.add_segment(a, b, kRulerColor);
  const float step = static_cast<float>(ruler_step(length * metres_per_unit) / metres_per_unit);
  const float tick = std::max(0.15f * step, 0.2f * mark);
  for (int k = 1; k * step < length * (1 - 1e-4f); ++k) {
    const Eigen::Vector3f at = a + k * step * dir;
    lines.add_segment(at - tick * side, at + tick * side, kRulerColor);
  }
  for (const Eigen::Vector3f& end : {a, b}) lines.add_segment(end - 2.5f * tick * side, end + 2.5f * tick * side, kRulerColor);
}

}  // namespace

double ruler_step(double length) {
  if (!(length > 0)) return 0;
  const double raw = length / kRulerMaxTicks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double f : {1.0, 2.0, 5.0})
    if (f * power >= raw * (1 - 1e-9)) return f * power;
  return 10 * power;
}

void add_rulers(const MeasureTool& tool, const Scene4D& scene, const Eigen::Vector3f& up, float mark,
                render::LineLayer& lines) {
  const double metres_per_unit = scene.metric() ? scene.metres_per_unit : 1;
  for (const Measurement& m : tool.measurements()) {
    add_ruler(m.a.position, m.b.position, metres_per_unit, up, mark, lines);
    if (m.kind == MeasureKind::PointToRoad) {  // where it meets the road: a cross flat on it
      const Eigen::Vector3f x = across(up, up), y = up.cross(x).normalized();
      for (const Eigen::Vector3f& d : {x, y}) lines.add_segment(m.b.position - mark * d, m.b.position + mark * d, kRulerColor);
    }
  }
  if (tool.pending()) {
    const Eigen::Vector3f p = tool.pending()->position;
    for (int axis = 0; axis < 3; ++axis)
      lines.add_segment(p - mark * Eigen::Vector3f::Unit(axis), p + mark * Eigen::Vector3f::Unit(axis), kRulerColor);
  }
}

std::vector<RulerLabel> ruler_labels(const MeasureTool& tool, const Scene4D& scene, const render::Camera& camera) {
  std::vector<RulerLabel> labels;
  for (const Measurement& m : tool.measurements()) {
    const auto pixel = camera.project((m.a.position + m.b.position) / 2);
    if (pixel) labels.push_back({pixel->head<2>(), measurement_label(m, scene)});
  }
  return labels;
}

}  // namespace lfg::ui
