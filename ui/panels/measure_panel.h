#pragma once
// The measuring tool's window, at the top right of the 3D view while the tool is on (M, or the layers
// panel's box) or holds measurements: the pick mode (clicks in the view pick points instead of
// frustums), what a click measures (two points, or a point and the road under it), the measurements
// made, each removable, and Clear. The values are in the
// scene's units (metres and km/h when it has a metric scale); the rulers are drawn in the view.
#include "ui/panel.h"

namespace lfg::ui {

class MeasurePanel final : public Panel {
 public:
  const char* name() const override { return "Measure"; }
  void draw(PanelContext& context) override;
};

}  // namespace lfg::ui
