#pragma once
// The help overlay (H, F1 or the layers panel's "?"): Close and Reset layout (puts every panel the user
// moved back in its slot), then every shortcut and mouse gesture, across the middle of the display from near its top.
#include "ui/panel.h"

namespace lfg::ui {

class HelpOverlay final : public Panel {
 public:
  const char* name() const override { return "Help"; }
  void draw(PanelContext& context) override;
};

}  // namespace lfg::ui
