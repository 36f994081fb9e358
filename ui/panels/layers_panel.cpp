#include "ui/panels/layers_panel.h"

#include <imgui.h>

#include "render/color_maps.h"
#include "ui/docked_window.h"

namespace lfg::ui {
namespace {

template <size_t N>
bool combo(const char* label, int* index, const std::array<const char*, N>& names) {
  return ImGui::Combo(label, index, names.data(), static_cast<int>(N));
}

}  // namespace

void LayersPanel::draw(PanelContext& context) {
  const DockedWindow window(context, *this, ImGuiWindowFlags_NoCollapse);
  ViewerState& state = context.state;
  if (ImGui::Button("Open...")) state.show_open = !state.show_open;
  context.remember_item("Open...");
  ImGui::SameLine();
  if (ImGui::Button("Export...")) state.show_export = !state.show_export;
  context.remember_item("Export...");
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) state.screenshot_requested = true;
  context.remember_item("Screenshot");
  ImGui::SameLine();
  if (ImGui::Button("?")) state.show_help = !state.show_help;
  context.remember_item("?");
  if (state.show_open) draw_open(context);
  if (!context.status.empty()) ImGui::TextWrapped("%s", context.status.c_str());
  ImGui::Separator();
  draw_layers(state.layers);
  ImGui::Separator();
  int camera = static_cast<int>(state.camera_mode);
  if (combo("camera", &camera, kCameraModeNames)) state.camera_mode = static_cast<CameraMode>(camera);
  if (ImGui::Button("Reset view (R)")) state.reset_view_requested = true;
  ImGui::SameLine();
  ImGui::Checkbox("measure (M)", &state.measure.active);
  context.remember_item("Measure in the layers panel");
  if (context.scene) {
    ImGui::Separator();
    const Scene4D& s = context.scene->scene;
    ImGui::Text("%zu static points, %zu predicted", s.static_cloud.size(), s.predicted_cloud.size());
    ImGui::Text("%zu frames, %zu instances, %zu splats", s.cameras.size(), s.instances.size(),
                context.scene->splats.static_gaussians.size() + context.scene->splats.dynamic_count());
    ImGui::Text("sort %.1f ms", context.view.last_sort_ms());
    // Which units the scene's distances are in, and why (the viewer's measurements read in them).
    ImGui::TextWrapped("units: %s", s.metric() ? ("metres, " + s.scale_from).c_str() : "the model's own (no metric scale)");
  }
}

// The path field and the recent files under the buttons.
void LayersPanel::draw_open(PanelContext& context) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, "%s", open_path_.c_str());
  ImGui::SetNextItemWidth(-60);
  const bool enter = ImGui::InputText("##path", buffer, sizeof buffer, ImGuiInputTextFlags_EnterReturnsTrue);
  open_path_ = buffer;
  ImGui::SameLine();
  if ((ImGui::Button("Open") || enter) && !open_path_.empty()) {
    context.open(open_path_);
    context.state.show_open = false;
  }
  ImGui::TextDisabled("(or drop a file on the window)");
  if (!context.recent.empty()) ImGui::TextUnformatted("recent:");
  std::string chosen;
  for (const std::string& r : context.recent) {
    if (ImGui::Selectable(std::filesystem::path(r).filename().string().append("##").append(r).c_str())) chosen = r;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
    context.remember_item("recent " + r);
  }
  if (!chosen.empty()) {
    open_path_ = chosen;
    context.open(chosen);
    context.state.show_open = false;
  }
}

// Which layers, how they are coloured and filtered, and the classes shown.
void LayersPanel::draw_layers(render::LayerOptions& l) {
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
  ImGui::SameLine();
  ImGui::Checkbox("sky", &l.sky);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the sky the frames saw, drawn behind the scene at infinity");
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
}

}  // namespace lfg::ui
