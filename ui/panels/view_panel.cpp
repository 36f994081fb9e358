#include "ui/panels/view_panel.h"

#include <imgui.h>

#include <cstdio>

#include "ui/color_legend.h"
#include "ui/ruler.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {

void ViewPanel::draw(PanelContext& c) {
  fps_ = 0.9 * fps_ + 0.1 * (c.dt > 0 ? 1 / c.dt : 0);
  const PanelRect r = c.slot(dock());
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin(name(), nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();
  const int width = static_cast<int>(r.w), height = static_cast<int>(r.h);
  if (c.frame_scene && c.scene) {
    controller_.frame_scene(c.scene->scene, c.view.scale(), r.w / r.h);
    c.frame_scene = false;
  }
  ImGui::InvisibleButton("view", ImVec2(r.w, r.h),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  handle_mouse_and_keys(c, r);
  click(c, r);

  const int cursor_camera = c.scene ? c.visible.camera : -1;
  static const Scene4D empty_scene;
  c.camera = controller_.camera(c.state.camera_mode, c.scene ? c.scene->scene : empty_scene, cursor_camera, width,
                                height, c.dt);
  c.view.render(c.state, c.visible, c.state.timeline.time(), c.camera, c.wait_for_work);

  // Hovering a point (not while dragging) says what it is.
  if (c.scene && ImGui::IsItemHovered() && !ImGui::IsItemActive()) {
    const ImVec2 m = ImGui::GetMousePos();
    hover_.show(c.scene->scene, c.state.layers, c.visible, c.view.scale(), c.camera, m.x - r.x, m.y - r.y,
                c.state.timeline.time());
  }
  draw_picture(c, r, cursor_camera);
  ImGui::End();
}

// Drags orbit and pan, the wheel zooms toward the cursor, W A S D Q E fly: on the "view" button just drawn.
void ViewPanel::handle_mouse_and_keys(PanelContext& c, const PanelRect& r) {
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) controller_.drag_rotate(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      controller_.drag_pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<int>(r.h));
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    const ImVec2 m = ImGui::GetMousePos();
    const render::Ray cursor = render::pixel_ray(c.camera, m.x - r.x, m.y - r.y);  // the last frame's camera
    controller_.wheel(io.MouseWheel, &cursor);
  }
  if (c.state.camera_mode == CameraMode::Fly && !io.WantTextInput) {
    const float step = controller_.move_speed() * static_cast<float>(c.dt);
    Eigen::Vector3f move = Eigen::Vector3f::Zero();
    if (ImGui::IsKeyDown(GLFW_KEY_W)) move.z() += step;
    if (ImGui::IsKeyDown(GLFW_KEY_S)) move.z() -= step;
    if (ImGui::IsKeyDown(GLFW_KEY_D)) move.x() += step;
    if (ImGui::IsKeyDown(GLFW_KEY_A)) move.x() -= step;
    if (ImGui::IsKeyDown(GLFW_KEY_E)) move.y() -= step;  // y points down: E rises
    if (ImGui::IsKeyDown(GLFW_KEY_Q)) move.y() += step;
    if (!move.isZero()) controller_.fly_move(move);
  }
}

// A click (press and release without dragging): the measuring tool picks the point under it when it is
// on, else a frustum under it is flown through.
void ViewPanel::click(PanelContext& c, const PanelRect& r) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool clicked = ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
                       io.MouseDragMaxDistanceSqr[0] < io.MouseDragThreshold * io.MouseDragThreshold;
  if (!c.scene || !clicked) return;
  if (c.state.measure.active)
    pick_measure_point(c, r);
  else if (c.state.layers.cameras)
    pick_frustum(c, r);
}

// The drawn point under the cursor (the one the hover reads out) is the measuring tool's next end.
void ViewPanel::pick_measure_point(PanelContext& c, const PanelRect& r) {
  const ImVec2 m = ImGui::GetMousePos();
  const auto picked = point_under_cursor(c.scene->scene, c.state.layers, c.visible, c.view.scale(), c.camera,
                                         m.x - r.x, m.y - r.y);
  if (!picked) return;
  const bool moving = picked->set == render::PointSet::Moving;
  c.state.measure.pick(c.scene->scene, {picked->position, c.state.timeline.time(), moving ? picked->instance : -1, moving});
}

// A frustum under the cursor: the cursor moves to its frame and the view glides into its camera.
void ViewPanel::pick_frustum(PanelContext& c, const PanelRect& r) {
  const Scene4D& scene = c.scene->scene;
  // Only the frustums on screen can be picked.
  const std::vector<int> drawn = render::drawn_cameras(scene, c.state.layers, c.state.timeline.time());
  std::vector<render::FrustumShape> frustums;
  for (const int i : drawn) {
    const SceneCamera& cam = scene.cameras[i];
    frustums.push_back({cam.cam_to_world, cam.intrinsics, cam.width, cam.height, c.view.scale().frustum_depth});
  }
  const ImVec2 m = ImGui::GetMousePos();
  const int picked = render::pick_frustum(render::pixel_ray(c.camera, m.x - r.x, m.y - r.y), frustums);
  if (picked < 0) return;
  const int hit = drawn[picked];
  const SceneCamera& cam = scene.cameras[hit];
  TimelineState& tl = c.state.timeline;
  c.state.selection.camera = hit;
  tl.clock().pause();
  tl.seek(cam.time);
  tl.set_preference(cam.is_future ? FramePreference::Predicted : FramePreference::Observed);
  c.visible = visible_at(scene, cam.time, tl.preference(), tl.timeline().period());
  c.state.camera_mode = CameraMode::ThroughFrame;
  controller_.start_glide(0.6);
}

// The rendered image, letterbox bars through a frame's camera, a hint while nothing is open, the status
// band and the colour legend.
void ViewPanel::draw_picture(PanelContext& c, const PanelRect& r, int cursor_camera) {
  const float x = r.x, y = r.y, w = r.w, h = r.h;
  const int width = static_cast<int>(w), height = static_cast<int>(h);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  // The framebuffer's rows run bottom to top: flip v.
  draw->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(c.view.texture())), ImVec2(x, y),
                 ImVec2(x + w, y + h), ImVec2(0, 1), ImVec2(1, 0));
  if (c.scene && c.state.camera_mode == CameraMode::ThroughFrame && cursor_camera >= 0) {
    const SceneCamera& frame = c.scene->scene.cameras[cursor_camera];
    if (frame.intrinsics.valid()) {  // bars beside the frame's picture (the controller letterboxes it)
      const Eigen::Vector4f b = render::frame_rect(frame.width, frame.height, width, height, render::FrameFit::Letterbox);
      const ImU32 bar = IM_COL32(0, 0, 0, 255);
      draw->AddRectFilled(ImVec2(x, y), ImVec2(x + b[0], y + h), bar);
      draw->AddRectFilled(ImVec2(x + b[2], y), ImVec2(x + w, y + h), bar);
      draw->AddRectFilled(ImVec2(x, y), ImVec2(x + w, y + b[1]), bar);
      draw->AddRectFilled(ImVec2(x, y + b[3]), ImVec2(x + w, y + h), bar);
    }
  }
  if (!c.scene) {
    const char* hint = c.decoded    ? "waiting for the model's first window"
                       : c.loading() ? "loading..."
                                     : "drop a clip, a scene folder or a prediction .npz here";
    const ImVec2 size = ImGui::CalcTextSize(hint);
    draw->AddText(ImVec2(x + (w - size.x) / 2, y + h / 2), IM_COL32(200, 200, 200, 255), hint);
  }
  if (c.scene) draw_ruler_labels(c, r);
  char info[192];
  std::snprintf(info, sizeof info, "%s  |  %.0f fps  |  %zu points, %zu splats%s%s",
                kCameraModeNames[static_cast<int>(c.state.camera_mode)], fps_, c.view.points_drawn(),
                c.view.splats_drawn(), c.view.busy() ? "  |  updating layers" : "",
                c.state.measure.active ? "  |  measuring: click a point" : "");
  // On a dark band of its own, so it reads over white points and bright sky.
  const ImVec2 at(x + 8, y + 6), size = ImGui::CalcTextSize(info);
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2), IM_COL32(0, 0, 0, 160), 3);
  draw->AddText(at, IM_COL32(230, 230, 230, 230), info);
  if (c.scene) draw_color_legend(draw, ImVec2(x, y + h), c.state.layers.color, 2 * c.view.scale().extent);
}

// Each ruler's value beside its middle, on a dark band like the status line's.
void ViewPanel::draw_ruler_labels(PanelContext& c, const PanelRect& r) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (const RulerLabel& label : ruler_labels(c.state.measure, c.scene->scene, c.camera)) {
    const ImVec2 at(r.x + label.pixel.x() + 6, r.y + label.pixel.y() - 6), size = ImGui::CalcTextSize(label.text.c_str());
    draw->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + size.x + 3, at.y + size.y + 1), IM_COL32(0, 0, 0, 170), 3);
    draw->AddText(at, IM_COL32(kRulerColor[0], kRulerColor[1], kRulerColor[2], 255), label.text.c_str());
  }
}

}  // namespace lfg::ui
