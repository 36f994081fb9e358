#pragma once
// The ImGui window of a docked panel, open for the life of this object: placed where the layout says (its
// slot, or where the user moved it), movable by its title bar and resizable, and noted in the layout when
// the user moves or resizes it. The resize grip shows only under the mouse, so the default layout looks
// as the fixed one did.
#include <imgui.h>

#include "ui/panel.h"

namespace lfg::ui {

class DockedWindow {
 public:
  DockedWindow(PanelContext& context, const Panel& panel, ImGuiWindowFlags flags);
  ~DockedWindow() { ImGui::End(); }
  DockedWindow(const DockedWindow&) = delete;
  DockedWindow& operator=(const DockedWindow&) = delete;
};

}  // namespace lfg::ui
