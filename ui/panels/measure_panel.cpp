#include "ui/panels/measure_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <string>

namespace lfg::ui {

void MeasurePanel::draw(PanelContext& context) {
  MeasureTool& tool = context.state.measure;
  // Only while it is wanted: it covers a corner of the view.
  if (!context.scene || (!tool.active && tool.measurements().empty() && !tool.pending())) return;
  const Scene4D& scene = context.scene->scene;
  const PanelRect view = context.slot(Dock::Center);
  const float width = std::min(230.0f, view.w - 20);
  // Top right of the view, clear of the status band; the user may move it.
  ImGui::SetNextWindowPos(ImVec2(view.x + view.w - 10, view.y + 30), ImGuiCond_FirstUseEver, ImVec2(1, 0));
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, FLT_MAX));
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin(name(), nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::Checkbox("measure (M)", &tool.active);
  context.remember_item("measure (M)");
  if (tool.active) {
    int kind = static_cast<int>(tool.kind);
    ImGui::RadioButton("two points", &kind, static_cast<int>(MeasureKind::TwoPoints));
    context.remember_item("two points");
    ImGui::SameLine();
    ImGui::RadioButton("point to road", &kind, static_cast<int>(MeasureKind::PointToRoad));
    context.remember_item("point to road");
    tool.kind = static_cast<MeasureKind>(kind);
  }
  if (!tool.note().empty()) ImGui::TextWrapped("%s", tool.note().c_str());
  const std::string units = !scene.metric()            ? "the model's units (no metric scale)"
                            : scene.scale_from.empty() ? "metres"
                                                       : "metres (" + scene.scale_from + ")";
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("in %s", units.c_str());
  ImGui::PopStyleColor();
  const std::vector<Measurement>& list = tool.measurements();
  int removed = -1;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string id = std::to_string(i);
    if (ImGui::SmallButton(("x##" + id).c_str())) removed = static_cast<int>(i);
    context.remember_item("remove measurement " + id);
    ImGui::SameLine();
    ImGui::TextWrapped("%s", measurement_text(list[i], scene).c_str());
  }
  if (removed >= 0) tool.remove(static_cast<size_t>(removed));
  if (!list.empty() || tool.pending()) {
    if (ImGui::Button("Clear")) tool.clear();
    context.remember_item("Clear measurements");
  }
  ImGui::End();
}

}  // namespace lfg::ui
