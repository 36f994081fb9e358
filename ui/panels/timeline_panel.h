#pragma once
// The timeline along the bottom: transport buttons, speed, the cursor's frame, and the bar with one tick
// per frame (observed blue above the centre line, predicted red below, decoded frames no window holds
// yet grey), window spans and the cursor. Dragging the bar scrubs.
#include "ui/panel.h"

namespace lfg::ui {

// The item under which the timeline remembers its bar's time axis: x0 and x1 are where the start and the
// end of the timeline are, y0 and y1 the bar's top and bottom.
inline constexpr const char* kTimelineAxis = "timeline axis";

class TimelinePanel final : public Panel {
 public:
  const char* name() const override { return "Timeline"; }
  Dock dock() const override { return Dock::Bottom; }
  void draw(PanelContext& context) override;
};

}  // namespace lfg::ui
