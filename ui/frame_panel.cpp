// The frame panel on the right: the input frame at the cursor with an overlay; a predicted frame gets a
// dashed red outline and says which observed frame it was predicted from; while a clip is predicted, a
// decoded frame no window holds yet is shown as decoded and marked as waiting for the model.
#include <imgui.h>

#include <algorithm>

#include "ui/frame_overlay.h"
#include "ui/viewer.h"

namespace lfg::ui {
namespace {

void dashed_rect(ImDrawList* draw, ImVec2 a, ImVec2 b, ImU32 color, float dash, float thickness) {
  auto dashed_line = [&](ImVec2 p, ImVec2 q) {
    const float len = std::hypot(q.x - p.x, q.y - p.y);
    for (float s = 0; s < len; s += 2 * dash) {
      const float e = std::min(len, s + dash);
      draw->AddLine(ImVec2(p.x + (q.x - p.x) * s / len, p.y + (q.y - p.y) * s / len),
                    ImVec2(p.x + (q.x - p.x) * e / len, p.y + (q.y - p.y) * e / len), color, thickness);
    }
  };
  dashed_line(a, ImVec2(b.x, a.y));
  dashed_line(ImVec2(b.x, a.y), b);
  dashed_line(b, ImVec2(a.x, b.y));
  dashed_line(ImVec2(a.x, b.y), a);
}

}  // namespace

void Viewer::draw_frame_image(bool predicted) {
  const float avail = ImGui::GetContentRegionAvail().x;
  const float scale = avail / frame_texture_.width();
  const ImVec2 size(avail, frame_texture_.height() * scale);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(frame_texture_.id())), size);
  remember_item("frame image");
  if (predicted)
    dashed_rect(ImGui::GetWindowDrawList(), ImVec2(p0.x + 1, p0.y + 1), ImVec2(p0.x + size.x - 1, p0.y + size.y - 1),
                IM_COL32(render::kPredictedColor[0], render::kPredictedColor[1], render::kPredictedColor[2], 255), 8, 3);
}

void Viewer::draw_frame_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Frame", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  int overlay = static_cast<int>(state_.overlay);
  ImGui::Combo("overlay", &overlay, kFrameOverlayNames.data(), static_cast<int>(kFrameOverlayNames.size()));
  state_.overlay = static_cast<FrameOverlay>(overlay);
  const ImU32 waiting_color = IM_COL32(240, 200, 90, 255);
  // The frame at the cursor by the scene-at-time rule (the timeline's latest tick): a decoded frame no
  // window holds yet shows as decoded, marked as waiting for the model.
  const int tick = state_.timeline.current_tick();
  int i = -1;  // the decoded frame at the cursor; a timeline whose tick decoded_ lacks gets none
  if (decoded_ && tick >= 0 && state_.timeline.timeline().ticks()[tick].waiting) {
    const auto& indices = decoded_->frame_index;
    const auto found = std::find(indices.begin(), indices.end(), state_.timeline.timeline().ticks()[tick].frame_index);
    if (found != indices.end()) i = static_cast<int>(found - indices.begin());
  }
  if (i >= 0) {
    const TimelineTick& k = state_.timeline.timeline().ticks()[tick];
    if (i != frame_decoded_) {
      frame_texture_.upload(decoded_->frames[i]);
      frame_decoded_ = i;
      frame_camera_ = -2;
    }
    draw_frame_image(false);
    ImGui::PushStyleColor(ImGuiCol_Text, waiting_color);
    ImGui::TextWrapped("frame %d, decoded: WAITING FOR THE MODEL", k.frame_index);
    if (state_.overlay != FrameOverlay::None) ImGui::TextWrapped("no %s map until a window holds this frame",
                                                                 kFrameOverlayNames[overlay]);
    ImGui::PopStyleColor();
    ImGui::Text("t = %.2f s", k.time);
    ImGui::End();
    return;
  }
  const int cam_index = scene_ ? visible_.camera : -1;
  if (cam_index < 0) {
    ImGui::TextDisabled("no frame at the cursor");
    ImGui::End();
    return;
  }
  const SceneCamera& cam = scene_->scene.cameras[cam_index];
  if (cam_index != frame_camera_ || state_.overlay != frame_overlay_) {
    const Prediction* p = scene_->prediction ? &*scene_->prediction : nullptr;
    const cv::Mat picture = frame_picture(cam, p ? find_predicted_frame(*p, cam) : nullptr, p ? p->width : 0,
                                          p ? p->height : 0, state_.overlay);
    if (!picture.empty()) frame_texture_.upload(picture);
    frame_camera_ = picture.empty() ? -1 : cam_index;
    frame_decoded_ = -1;
    frame_overlay_ = state_.overlay;
  }
  if (frame_camera_ == cam_index && !frame_texture_.empty()) {
    draw_frame_image(cam.is_future);
  } else {
    ImGui::TextDisabled("no image for this frame");
  }
  if (cam.is_future) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(render::kPredictedColor[0], render::kPredictedColor[1], render::kPredictedColor[2], 255));
    ImGui::TextWrapped("frame %d, PREDICTED by window %d from frame %d", cam.frame_index, cam.window, cam.predicted_from);
    ImGui::PopStyleColor();
  } else {
    ImGui::Text("frame %d, observed (window %d)", cam.frame_index, cam.window);
  }
  ImGui::Text("t = %.2f s", cam.time);
  if (state_.overlay != FrameOverlay::None && !scene_->prediction) {
    if (loading()) {  // a streamed scene: the maps come with the finished one
      ImGui::PushStyleColor(ImGuiCol_Text, waiting_color);
      ImGui::TextWrapped("WAITING FOR THE MODEL: the %s map comes with the finished scene", kFrameOverlayNames[overlay]);
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled("overlays need the prediction (open a .npz or a clip)");
    }
  }
  ImGui::End();
}

}  // namespace lfg::ui
