#include "ui/panels/progress_panel.h"

#include <imgui.h>

#include <algorithm>

namespace lfg::ui {

void ProgressPanel::draw(PanelContext& context) {
  BackgroundJob<LoadedScene>& job = context.load_job;
  const bool working = job.running();
  if (!working && context.error.empty()) return;
  const PanelRect view = context.slot(Dock::Center);
  ImGui::SetNextWindowPos(ImVec2(view.x + 20, 40), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(std::min(420.0f, view.w - 40), 0));
  // Titled for what it holds: a failure alone is an error, not work in progress.
  ImGui::Begin(working ? "Working" : "Error", nullptr,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
  if (working) {
    Progress* p = job.progress();
    ImGui::Text("Opening %s", job.name().c_str());
    ImGui::ProgressBar(static_cast<float>(p->fraction()), ImVec2(-1, 0), p->stage().c_str());
    const double eta = p->eta_seconds();
    if (eta >= 0)
      ImGui::Text("%.0f s elapsed, about %.0f s left", p->elapsed_seconds(), eta);
    else
      ImGui::Text("%.0f s elapsed", p->elapsed_seconds());
    if (ImGui::Button("Cancel")) job.cancel();
    context.remember_item("Cancel");
  }
  if (!context.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 100, 255));
    ImGui::TextWrapped("%s", context.error.c_str());
    ImGui::PopStyleColor();
    if (ImGui::Button("Dismiss")) context.error.clear();
  }
  ImGui::End();
}

}  // namespace lfg::ui
