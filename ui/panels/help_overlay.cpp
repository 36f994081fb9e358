#include "ui/panels/help_overlay.h"

#include <imgui.h>

#include <string>

namespace lfg::ui {
namespace {

void draw_keys_and_gestures() {
  if (!ImGui::BeginTable("keys", 2)) return;
  // One row per action, its keys joined ("H or F1"), so the overlay fits a small window.
  const auto& table = shortcuts();
  for (size_t i = 0; i < table.size(); ++i) {
    bool first = true;
    std::string keys;
    for (size_t j = 0; j < table.size(); ++j)
      if (table[j].action == table[i].action) {
        if (j < i) first = false;
        keys += (keys.empty() ? "" : " or ") + std::string(table[j].label);
      }
    if (!first) continue;
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(keys.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(table[i].what);
  }
  const char* mouse[][2] = {{"left drag", "orbit (fly: look around)"},
                            {"right / middle drag", "pan"},
                            {"wheel", "zoom toward the cursor (fly: move forward)"},
                            {"click a frustum", "fly through that frame's camera"},
                            {"hover a point", "its class, confidence, distance and source frames"},
                            {"W A S D Q E", "move (fly mode)"},
                            {"drag the timeline", "scrub"},
                            {"drop a file", "open it"}};
  for (const auto& row : mouse) {
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(row[0]);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(row[1]);
  }
  ImGui::EndTable();
}

}  // namespace

void HelpOverlay::draw(PanelContext& context) {
  bool& shown = context.state.show_help;
  if (!shown) return;
  // Across the middle, from near the top: on a display shorter than the overlay the buttons, which come
  // first, stay on screen and only the last rows of the table are cut.
  ImGui::SetNextWindowPos(ImVec2(context.display_w / 2, 10), ImGuiCond_Always, ImVec2(0.5f, 0));
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin(name(), &shown, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  // Centred on the display, the overlay can cover the "?" that opened it: it closes itself too.
  if (ImGui::Button("Close")) shown = false;
  context.remember_item("Close help");
  ImGui::SameLine();
  if (ImGui::Button("Reset layout")) context.layout.reset();
  context.remember_item("Reset layout");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Panels move by their title bar and resize by an edge or corner, and stay where they\n"
                      "are put, in later runs too; this puts every one back where it started.");
  draw_keys_and_gestures();
  ImGui::End();
}

}  // namespace lfg::ui
