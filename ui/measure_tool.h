#pragma once
// The measuring tool's state (plain C++, part of ViewerState): whether a click in the 3D view measures,
// how (two points, or a point and the road under it), the first end of a two-point measurement while it
// waits for its second, and the measurements made. The 3D view feeds it the points clicked, the measure
// panel lists and clears them, and the ruler overlay (ui/ruler.h) draws them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ui/measure.h"

namespace lfg::ui {

class MeasureTool {
 public:
  bool active = false;  // clicks in the 3D view pick points (instead of frustums)
  MeasureKind kind = MeasureKind::TwoPoints;

  // A point clicked in the 3D view: the first end of a two-point measurement, its second (which adds
  // the measurement), or a point measured to the road. Returns false, with note() saying why, when no
  // road is found under it.
  bool pick(const Scene4D& scene, const MeasureEnd& end);
  void remove(size_t index);
  void clear();  // the measurements and a waiting first end (another scene: they measured the last one)

  const std::optional<MeasureEnd>& pending() const { return pending_; }
  const std::vector<Measurement>& measurements() const { return measurements_; }
  const std::string& note() const { return note_; }  // what the last pick did, for the panel
  // Changes with every change of what the rulers show, so the 3D view rebuilds them only then.
  uint64_t generation() const { return generation_; }

 private:
  std::optional<MeasureEnd> pending_;
  std::vector<Measurement> measurements_;
  std::string note_;
  uint64_t generation_ = 0;
};

}  // namespace lfg::ui
