#include "recon/fusion/prediction_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

namespace lfg::fusion {
namespace {

struct Accumulator {
  int pairs = 0;
  double translation_sum = 0, translation_max = 0, rotation_sum = 0;

  void add(double translation, double rotation_deg) {
    ++pairs;
    translation_sum += translation;
    translation_max = std::max(translation_max, translation);
    rotation_sum += rotation_deg;
  }
  PredictionErrorStats stats() const {
    PredictionErrorStats s;
    s.pairs = pairs;
    if (pairs == 0) return s;
    s.mean_translation = translation_sum / pairs;
    s.max_translation = translation_max;
    s.mean_rotation_deg = rotation_sum / pairs;
    return s;
  }
};

// Angle of the rotation between two poses' rotation parts, in degrees.
double rotation_angle_deg(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) {
  const Eigen::Matrix3d r = a.topLeftCorner<3, 3>().cast<double>().transpose() * b.topLeftCorner<3, 3>().cast<double>();
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

PredictionErrorReport instance_prediction_errors(const Scene4D& scene) {
  PredictionErrorReport report;
  Accumulator all;
  std::map<int, Accumulator> by_horizon;
  for (const DynamicInstance& inst : scene.instances) {
    std::map<int, const Eigen::Matrix4f*> observed;  // frame index -> observed pose
    for (size_t k = 0; k < inst.frame_index.size(); ++k)
      if (k >= inst.is_future.size() || !inst.is_future[k]) observed[inst.frame_index[k]] = &inst.object_to_world[k];
    Accumulator acc;
    for (const PredictedPose& p : inst.predicted) {
      const auto it = observed.find(p.frame_index);
      if (it == observed.end()) continue;  // not tracked there: nothing to compare with
      const double translation =
          (p.object_to_world.topRightCorner<3, 1>() - it->second->topRightCorner<3, 1>()).cast<double>().norm();
      const double rotation = rotation_angle_deg(p.object_to_world, *it->second);
      acc.add(translation, rotation);
      all.add(translation, rotation);
      by_horizon[p.frame_index - p.predicted_from].add(translation, rotation);
    }
    if (acc.pairs > 0) report.instances.push_back({inst.id, acc.stats()});
  }
  std::sort(report.instances.begin(), report.instances.end(),
            [](const auto& a, const auto& b) { return a.instance_id < b.instance_id; });
  for (const auto& [horizon, acc] : by_horizon) report.horizons.push_back({horizon, acc.stats()});
  report.all = all.stats();
  return report;
}

}  // namespace lfg::fusion
