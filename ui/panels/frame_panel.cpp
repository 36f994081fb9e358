#include "ui/panels/frame_panel.h"

#include <imgui.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "recon/error.h"
#include "ui/docked_window.h"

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

// CAM's picture with OVERLAY from the prediction in memory, else from the frame read from the scene
// folder's prediction file.
cv::Mat picture_of(const LoadedScene& scene, const SceneCamera& cam, FrameOverlay overlay) {
  if (scene.prediction) {
    const Prediction& p = *scene.prediction;
    return frame_picture(cam, find_predicted_frame(p, cam), p.width, p.height, overlay);
  }
  if (!scene.prediction_file) return frame_picture(cam, nullptr, 0, 0, overlay);
  const PredictionFrames& file = *scene.prediction_file;
  const int k = overlay == FrameOverlay::None ? -1 : predicted_frame_index(file.frames(), cam);
  if (k < 0) return frame_picture(cam, nullptr, file.width(), file.height(), overlay);
  try {
    const PredictedFrame frame = file.frame(static_cast<size_t>(k));
    return frame_picture(cam, &frame, file.width(), file.height(), overlay);
  } catch (const Error& e) {  // the file changed under the viewer: the frame without its map
    spdlog::warn("{}", e.what());
    return frame_picture(cam, nullptr, file.width(), file.height(), overlay);
  }
}

}  // namespace

void FramePanel::draw_frame_image(PanelContext& context, bool predicted) {
  const float avail = ImGui::GetContentRegionAvail().x;
  const float scale = avail / frame_texture_.width();
  const ImVec2 size(avail, frame_texture_.height() * scale);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(frame_texture_.id())), size);
  context.remember_item("frame image");
  if (predicted)
    dashed_rect(ImGui::GetWindowDrawList(), ImVec2(p0.x + 1, p0.y + 1), ImVec2(p0.x + size.x - 1, p0.y + size.y - 1),
                IM_COL32(render::kPredictedColor[0], render::kPredictedColor[1], render::kPredictedColor[2], 255), 8, 3);
}

void FramePanel::draw(PanelContext& context) {
  const DockedWindow window(context, *this, ImGuiWindowFlags_NoCollapse);
  if (context.shown_generation != generation_) {  // another scene, or more decoded frames: indices changed
    frame_camera_ = -2;
    frame_decoded_ = -1;
    generation_ = context.shown_generation;
  }
  ViewerState& state = context.state;
  int overlay = static_cast<int>(state.overlay);
  ImGui::Combo("overlay", &overlay, kFrameOverlayNames.data(), static_cast<int>(kFrameOverlayNames.size()));
  state.overlay = static_cast<FrameOverlay>(overlay);
  const ImU32 waiting_color = IM_COL32(240, 200, 90, 255);
  // The frame at the cursor by the scene-at-time rule (the timeline's latest tick): a decoded frame no
  // window holds yet shows as decoded, marked as waiting for the model.
  const int tick = state.timeline.current_tick();
  const Clip* decoded = context.decoded.get();
  int i = -1;  // the decoded frame at the cursor; a timeline whose tick the decoded frames lack gets none
  if (decoded && tick >= 0 && state.timeline.timeline().ticks()[tick].waiting) {
    const auto& indices = decoded->frame_index;
    const auto found = std::find(indices.begin(), indices.end(), state.timeline.timeline().ticks()[tick].frame_index);
    if (found != indices.end()) i = static_cast<int>(found - indices.begin());
  }
  if (i >= 0) {
    const TimelineTick& k = state.timeline.timeline().ticks()[tick];
    if (i != frame_decoded_) {
      frame_texture_.upload(decoded->frames[i]);
      frame_decoded_ = i;
      frame_camera_ = -2;
    }
    draw_frame_image(context, false);
    ImGui::PushStyleColor(ImGuiCol_Text, waiting_color);
    ImGui::TextWrapped("frame %d, decoded: WAITING FOR THE MODEL", k.frame_index);
    if (state.overlay != FrameOverlay::None) ImGui::TextWrapped("no %s map until a window holds this frame",
                                                                kFrameOverlayNames[overlay]);
    ImGui::PopStyleColor();
    ImGui::Text("t = %.2f s", k.time);
    return;
  }
  const LoadedScene* scene = context.scene.get();
  const int cam_index = scene ? context.visible.camera : -1;
  if (cam_index < 0) {
    ImGui::TextDisabled("no frame at the cursor");
    return;
  }
  const SceneCamera& cam = scene->scene.cameras[cam_index];
  if (cam_index != frame_camera_ || state.overlay != frame_overlay_) {
    const cv::Mat picture = picture_of(*scene, cam, state.overlay);
    if (!picture.empty()) frame_texture_.upload(picture);
    frame_camera_ = picture.empty() ? -1 : cam_index;
    frame_decoded_ = -1;
    frame_overlay_ = state.overlay;
  }
  if (frame_camera_ == cam_index && !frame_texture_.empty()) {
    draw_frame_image(context, cam.is_future);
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
  if (state.overlay != FrameOverlay::None && !scene->prediction && !scene->prediction_file) {
    if (context.loading()) {  // a streamed scene: the maps come with the finished one
      ImGui::PushStyleColor(ImGuiCol_Text, waiting_color);
      ImGui::TextWrapped("WAITING FOR THE MODEL: the %s map comes with the finished scene", kFrameOverlayNames[overlay]);
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled("overlays need the prediction (open a .npz or a clip)");
    }
  }
}

}  // namespace lfg::ui
