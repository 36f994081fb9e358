#pragma once
// Over the 3D view while a file loads: what is being opened, the stage, a progress bar, the time so far
// and left, and Cancel; after a failure, the error until it is dismissed. (It sits inside the 3D view
// because the frame panel shows the clip's frames while it loads.)
#include "ui/panel.h"

namespace lfg::ui {

class ProgressPanel final : public Panel {
 public:
  const char* name() const override { return "Progress"; }
  void draw(PanelContext& context) override;
};

}  // namespace lfg::ui
