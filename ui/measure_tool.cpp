#include "ui/measure_tool.h"

namespace lfg::ui {

bool MeasureTool::pick(const Scene4D& scene, const MeasureEnd& end) {
  ++generation_;
  if (kind == MeasureKind::PointToRoad) {
    pending_.reset();
    const std::optional<Measurement> m = measure_to_road(scene, end);
    if (!m) {
      note_ = "no road under that point (too few road points near it, or the scene has no classes)";
      return false;
    }
    measurements_.push_back(*m);
    note_ = measurement_label(*m, scene);
    return true;
  }
  if (!pending_) {
    pending_ = end;
    note_ = "first point picked: click the second";
    return true;
  }
  measurements_.push_back(measure_between(scene, *pending_, end));
  pending_.reset();
  note_ = measurement_label(measurements_.back(), scene);
  return true;
}

void MeasureTool::remove(size_t index) {
  if (index >= measurements_.size()) return;
  measurements_.erase(measurements_.begin() + static_cast<std::ptrdiff_t>(index));
  ++generation_;
}

void MeasureTool::clear() {
  if (measurements_.empty() && !pending_ && note_.empty()) return;
  measurements_.clear();
  pending_.reset();
  note_.clear();
  ++generation_;
}

}  // namespace lfg::ui
