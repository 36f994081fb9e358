#include "ui/panels/export_dialog.h"

#include <imgui.h>

namespace lfg::ui {

ExportDialog::ExportDialog(const std::filesystem::path& folder) : folder_(folder.string()) {
  options_.sequence = false;  // the slowest export; one click away in the dialog
}

void ExportDialog::draw(PanelContext& context) {
  if (!context.state.show_export) return;
  ImGui::SetNextWindowPos(ImVec2(context.slot(Dock::Center).x + 40, 80), ImGuiCond_Appearing);
  ImGui::Begin(name(), &context.state.show_export, ImGuiWindowFlags_AlwaysAutoResize);
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, "%s", folder_.c_str());
  ImGui::SetNextItemWidth(320);
  if (ImGui::InputText("folder", buffer, sizeof buffer)) folder_ = buffer;
  std::error_code ec;  // where that is, so a relative folder is no surprise
  const std::filesystem::path where = std::filesystem::absolute(folder_, ec).lexically_normal();
  ImGui::TextDisabled("= %s", ec ? folder_.c_str() : where.c_str());
  context.remember_item("export folder");
  auto& o = options_;
  // The static splats' formats are the table --format reads (splat/export_all.h), on one row by the
  // names --format takes (the file each writes in its tooltip), so the dialog stays short.
  ImGui::TextUnformatted("static splats:");
  for (const splat::SplatFormat& f : splat::splat_formats()) {
    ImGui::SameLine();
    ImGui::Checkbox(f.name, &(o.*f.enabled));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.label);
    context.remember_item(f.name);
  }
  const std::pair<const char*, bool*> others[] = {{"PLY sequence of moving splats (splats_sequence/)", &o.sequence},
                                                  {"point-cloud PLY (cloud_*.ply)", &o.point_clouds},
                                                  {"GLB with frustums (scene.glb)", &o.glb},
                                                  {"TUM trajectories (trajectory_*.txt)", &o.tum},
                                                  {"COLMAP text model (colmap/)", &o.colmap}};
  for (const auto& [label, enabled] : others) {
    ImGui::Checkbox(label, enabled);
    context.remember_item(label);
  }
  ImGui::SliderInt("SH degree", &o.sh_degree, 0, 3);
  const bool can = context.scene && !context.export_job.running();
  if (!can) ImGui::BeginDisabled();
  const bool export_clicked = ImGui::Button("Export");
  context.remember_item("Export");
  if (export_clicked) {
    context.export_job.start(
        [scene = context.scene, dir = std::filesystem::path(folder_), options = o](Progress& progress) {
          pipeline::Options run;
          run.exports = options;
          run.scene_dir = dir;
          // The shown scene and its splats are lent to the run: the job holds them alive.
          pipeline::Input input = pipeline::Input::fused(std::shared_ptr<const Scene4D>(scene, &scene->scene),
                                                         scene->source,
                                                         std::shared_ptr<const splat::GaussianScene>(scene, &scene->splats));
          pipeline::Callbacks callbacks;
          callbacks.progress = &progress;
          return pipeline::run(std::move(input), run, {}, callbacks).exports;
        },
        folder_);
  }
  if (!can) ImGui::EndDisabled();
  if (context.export_job.running()) {
    ImGui::SameLine();
    ImGui::TextUnformatted("exporting...");
  }
  for (const auto& f : context.exported)
    ImGui::BulletText("%s: %s", f.path.filename().string().c_str(), f.description.c_str());
  ImGui::End();
}

}  // namespace lfg::ui
