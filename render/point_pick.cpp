#include "render/point_pick.h"

#include <cmath>

namespace lfg::render {

std::optional<PickedPoint> pick_point(const Scene4D& scene, const LayerOptions& options, const VisibleAt& visible,
                                      const SceneScale& scale, const Ray& ray, float tolerance) {
  std::optional<PickedPoint> best;
  const float tan_tolerance = std::tan(tolerance);
  for (const DrawnPoints& d : drawn_point_sets(scene, options, visible)) {
    const PointCloud& c = *d.cloud;
    for (size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3f v = c.position[i] - ray.origin;
      const float along = v.dot(ray.direction);
      if (along <= 0 || (best && along >= best->distance)) continue;
      const float off = (v - along * ray.direction).norm();
      if (off > tan_tolerance * along || !draws_point(options, scale, c.label[i], c.confidence[i], c.position[i])) continue;
      PickedPoint p;
      p.set = d.set;
      p.index = i;
      p.position = c.position[i];
      p.label = c.label[i];
      p.confidence = c.confidence[i];
      p.frames = c.frame_count[i];
      p.observations = c.observations[i];
      p.is_future = d.set == PointSet::Predicted;
      if (d.frame) {
        p.frame_index = d.frame->frame_index;
        p.is_future = d.frame->is_future;
        p.predicted_from = d.frame->predicted_from;
        if (i < d.frame->instance.size()) p.instance = d.frame->instance[i];
      }
      p.distance = along;
      best = p;
    }
  }
  return best;
}

}  // namespace lfg::render
