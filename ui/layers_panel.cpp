// The layers panel on the left (open, export, screenshot, help; layers, colours, filters, camera) and
// the export dialog.
#include <imgui.h>

#include "render/color_maps.h"
#include "ui/viewer.h"

namespace lfg::ui {
namespace {

template <size_t N>
bool combo(const char* label, int* index, const std::array<const char*, N>& names) {
  return ImGui::Combo(label, index, names.data(), static_cast<int>(N));
}

}  // namespace

void Viewer::draw_layers_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Layers", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::Button("Open...")) show_open_ = !show_open_;
  remember_item("Open...");
  ImGui::SameLine();
  if (ImGui::Button("Export...")) show_export_ = !show_export_;
  remember_item("Export...");
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) state_.screenshot_requested = true;
  remember_item("Screenshot");
  ImGui::SameLine();
  if (ImGui::Button("?")) state_.show_help = !state_.show_help;
  remember_item("?");
  if (show_open_) {
    char buffer[1024];
    std::snprintf(buffer, sizeof buffer, "%s", open_path_.c_str());
    ImGui::SetNextItemWidth(-60);
    const bool enter = ImGui::InputText("##path", buffer, sizeof buffer, ImGuiInputTextFlags_EnterReturnsTrue);
    open_path_ = buffer;
    ImGui::SameLine();
    if ((ImGui::Button("Open") || enter) && !open_path_.empty()) {
      open(open_path_);
      show_open_ = false;
    }
    ImGui::TextDisabled("(or drop a file on the window)");
    if (!recent_.empty()) ImGui::TextUnformatted("recent:");
    std::string chosen;
    for (const std::string& r : recent_) {
      if (ImGui::Selectable(std::filesystem::path(r).filename().string().append("##").append(r).c_str())) chosen = r;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
      remember_item("recent " + r);
    }
    if (!chosen.empty()) {
      open_path_ = chosen;
      open(chosen);
      show_open_ = false;
    }
  }
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  ImGui::Separator();

  render::LayerOptions& l = state_.layers;
  ImGui::Checkbox("static cloud", &l.static_cloud);
  ImGui::Checkbox("predicted cloud", &l.predicted_cloud);
  ImGui::Checkbox("moving things", &l.dynamic);
  ImGui::Checkbox("cameras", &l.cameras);
  ImGui::SameLine();
  ImGui::Checkbox("all frustums", &l.all_frustums);
  ImGui::Checkbox("trajectory", &l.trajectory);
  ImGui::SameLine();
  ImGui::Checkbox("instances", &l.instances);
  ImGui::Checkbox("grid", &l.grid);
  int frames = static_cast<int>(l.frames);
  if (combo("frames", &frames, render::kFrameFilterLabels)) l.frames = static_cast<render::FrameFilter>(frames);
  int style = l.as_splats ? 1 : 0;
  ImGui::RadioButton("points", &style, 0);
  ImGui::SameLine();
  ImGui::RadioButton("splats", &style, 1);
  l.as_splats = style == 1;
  int mode = static_cast<int>(l.color);
  if (combo("colour", &mode, render::kPointColoringLabels)) l.color = static_cast<render::PointColoring>(mode);
  ImGui::SliderFloat("min confidence", &l.confidence_threshold, 0, 1, "%.2f");
  ImGui::SliderFloat("point size", &l.point_size, 1, 10, "%.1f px");
  ImGui::SliderFloat("splat scale", &l.splat_scale, 0.1f, 4, "%.2fx", ImGuiSliderFlags_Logarithmic);

  ImGui::Separator();
  ImGui::TextUnformatted("classes (untick to hide)");
  for (int c = 0; c < kNumClasses; ++c) {
    const auto rgb = render::class_color(c);
    ImGui::ColorButton(kClassNames[c], ImVec4(rgb[0] / 255.f, rgb[1] / 255.f, rgb[2] / 255.f, 1),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
    ImGui::SameLine();
    bool shown = !l.hidden_classes[c];
    if (ImGui::Checkbox(kClassNames[c], &shown)) l.hidden_classes[c] = !shown;
  }

  ImGui::Separator();
  int camera = static_cast<int>(state_.camera_mode);
  if (combo("camera", &camera, kCameraModeNames)) state_.camera_mode = static_cast<CameraMode>(camera);
  if (ImGui::Button("Reset view (R)")) state_.reset_view_requested = true;
  if (scene_) {
    ImGui::Separator();
    const Scene4D& s = scene_->scene;
    ImGui::Text("%zu static points, %zu predicted", s.static_cloud.size(), s.predicted_cloud.size());
    ImGui::Text("%zu frames, %zu instances, %zu splats", s.cameras.size(), s.instances.size(),
                scene_->splats.static_gaussians.size() + scene_->splats.dynamic_count());
    ImGui::Text("sort %.1f ms", view_->last_sort_ms());
  }
  ImGui::End();
}

void Viewer::draw_export_dialog() {
  if (!show_export_) return;
  ImGui::SetNextWindowPos(ImVec2(layout_.left + 40, 80), ImGuiCond_Appearing);
  ImGui::Begin("Export", &show_export_, ImGuiWindowFlags_AlwaysAutoResize);
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, "%s", export_dir_.c_str());
  ImGui::SetNextItemWidth(320);
  if (ImGui::InputText("folder", buffer, sizeof buffer)) export_dir_ = buffer;
  std::error_code ec;  // where that is, so a relative folder is no surprise
  const std::filesystem::path where = std::filesystem::absolute(export_dir_, ec).lexically_normal();
  ImGui::TextDisabled("= %s", ec ? export_dir_.c_str() : where.c_str());
  remember_item("export folder");
  auto& o = export_options_;
  const std::pair<const char*, bool*> formats[] = {{"3DGS PLY (splats_static.ply)", &o.splat_ply},
                                                   {".splat (splats_static.splat)", &o.splat_binary},
                                                   {"PLY sequence of moving splats (splats_sequence/)", &o.sequence},
                                                   {"point-cloud PLY (cloud_*.ply)", &o.point_clouds},
                                                   {"GLB with frustums (scene.glb)", &o.glb},
                                                   {"TUM trajectories (trajectory_*.txt)", &o.tum},
                                                   {"COLMAP text model (colmap/)", &o.colmap}};
  for (const auto& [label, enabled] : formats) {
    ImGui::Checkbox(label, enabled);
    remember_item(label);
  }
  ImGui::SliderInt("SH degree", &o.sh_degree, 0, 3);
  const bool can = scene_ && !export_job_.running();
  if (!can) ImGui::BeginDisabled();
  const bool export_clicked = ImGui::Button("Export");
  remember_item("Export");
  if (export_clicked) {
    export_job_.start(
        [scene = scene_, dir = std::filesystem::path(export_dir_), options = o](Progress& progress) {
          pipeline::Options run;
          run.exports = options;
          run.scene_dir = dir;
          // The shown scene and splats are lent to the run: the job holds them alive.
          pipeline::Input input = pipeline::Input::fused(std::shared_ptr<const Scene4D>(scene, &scene->scene),
                                                         scene->source,
                                                         std::shared_ptr<const splat::GaussianScene>(scene, &scene->splats));
          pipeline::Callbacks callbacks;
          callbacks.progress = &progress;
          return pipeline::run(std::move(input), run, {}, callbacks).exports;
        },
        "export");
  }
  if (!can) ImGui::EndDisabled();
  if (export_job_.running()) {
    ImGui::SameLine();
    ImGui::TextUnformatted("exporting...");
  }
  for (const auto& f : exported_) ImGui::BulletText("%s: %s", f.path.filename().string().c_str(), f.description.c_str());
  ImGui::End();
}

}  // namespace lfg::ui
