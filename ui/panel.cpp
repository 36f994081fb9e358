#include "ui/panel.h"

#include <imgui.h>

namespace lfg::ui {

void PanelContext::remember_item(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  items[name] = {a.x, a.y, b.x, b.y};
}

}  // namespace lfg::ui
