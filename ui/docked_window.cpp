#include "ui/docked_window.h"

namespace lfg::ui {

DockedWindow::DockedWindow(PanelContext& context, const Panel& panel, ImGuiWindowFlags flags) {
  const PanelLayout::Placement p = context.layout.place(panel.name(), context.slot(panel.dock()));
  if (p.apply) {
    ImGui::SetNextWindowPos(ImVec2(p.rect.x, p.rect.y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(p.rect.w, p.rect.h), ImGuiCond_Always);
  }
  ImGui::PushStyleColor(ImGuiCol_ResizeGrip, IM_COL32(0, 0, 0, 0));  // Begin draws the grip
  ImGui::Begin(panel.name(), nullptr, flags);
  ImGui::PopStyleColor();
  // Begin has applied this frame's drag or resize.
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  context.layout.note(panel.name(), {pos.x, pos.y, size.x, size.y});
}

}  // namespace lfg::ui
