#include "ui/panels/timeline_panel.h"

#include <imgui.h>

#include "ui/docked_window.h"

namespace lfg::ui {
namespace {

ImU32 color(const render::Rgba8& c, int alpha = -1) { return IM_COL32(c[0], c[1], c[2], alpha < 0 ? c[3] : alpha); }

std::string cursor_caption(const Timeline& timeline, int tick, double t) {
  char text[160];
  if (tick < 0) {
    std::snprintf(text, sizeof text, "t = %.2f s", t);
  } else {
    const TimelineTick& k = timeline.ticks()[tick];
    if (k.waiting && k.part >= 0)
      std::snprintf(text, sizeof text, "t = %.2f s  frame %d  in part %d of the clip, loading", t, k.frame_index, k.part);
    else if (k.waiting)
      std::snprintf(text, sizeof text, "t = %.2f s  frame %d  decoded, waiting for the model", t, k.frame_index);
    else if (k.is_future)
      std::snprintf(text, sizeof text, "t = %.2f s  frame %d  PREDICTED from frame %d (window %d)", t, k.frame_index,
                    k.predicted_from, k.window);
    else
      std::snprintf(text, sizeof text, "t = %.2f s  frame %d  observed (window %d)", t, k.frame_index, k.window);
  }
  return text;
}

}  // namespace

void TimelinePanel::draw(PanelContext& context) {
  // No title bar to drag it by, so it stays put (a press beside the bar must not move it); its top edge resizes it.
  const DockedWindow window(context, *this,
                            ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoCollapse |
                                ImGuiWindowFlags_NoMove);
  TimelineState& tl = context.state.timeline;
  PlaybackClock& clock = tl.clock();

  if (ImGui::Button("|<")) tl.seek(tl.timeline().start());
  ImGui::SameLine();
  if (ImGui::Button("<")) tl.step(-1);
  ImGui::SameLine();
  if (ImGui::Button(clock.playing() ? "Pause" : "Play", ImVec2(56, 0))) clock.toggle();
  ImGui::SameLine();
  if (ImGui::Button(">")) tl.step(+1);
  ImGui::SameLine();
  bool loop = clock.loop();
  if (ImGui::Checkbox("loop", &loop)) clock.set_loop(loop);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  char speed[16];
  std::snprintf(speed, sizeof speed, "%gx", clock.speed());
  if (ImGui::BeginCombo("speed", speed)) {
    for (double s : TimelineState::kSpeeds) {
      std::snprintf(speed, sizeof speed, "%gx", s);
      if (ImGui::Selectable(speed, s == clock.speed())) clock.set_speed(s);
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  bool predicted = tl.preference() == FramePreference::Predicted;
  if (ImGui::Checkbox("prefer predictions", &predicted))
    tl.set_preference(predicted ? FramePreference::Predicted : FramePreference::Observed);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Where a frame was both observed and predicted by an earlier window, show the prediction");
  ImGui::SameLine();
  const int tick = tl.current_tick();
  const bool future = tick >= 0 && tl.timeline().ticks()[tick].is_future;
  ImGui::PushStyleColor(ImGuiCol_Text, future ? color(render::kPredictedColor) : IM_COL32(220, 220, 220, 255));
  ImGui::TextUnformatted(cursor_caption(tl.timeline(), tick, tl.time()).c_str());
  ImGui::PopStyleColor();

  // The bar.
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float pad = 12;
  const float bar_w = ImGui::GetContentRegionAvail().x;
  const float bar_h = std::max(30.0f, ImGui::GetContentRegionAvail().y - 4);
  ImGui::InvisibleButton("bar", ImVec2(bar_w, bar_h));
  const TimelineAxis axis{origin.x + pad, origin.x + bar_w - pad, tl.timeline().start(), tl.timeline().end()};
  context.items[kTimelineAxis] = {axis.x0, origin.y, axis.x1, origin.y + bar_h};
  const float mouse_x = ImGui::GetIO().MousePos.x;
  if (ImGui::IsItemActivated()) tl.press(axis, mouse_x);
  else if (ImGui::IsItemActive()) tl.drag(axis, mouse_x);
  if (ImGui::IsItemDeactivated()) tl.release();

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float top = origin.y, bottom = origin.y + bar_h, mid = (top + bottom) / 2;
  draw->AddRectFilled(ImVec2(origin.x, top), ImVec2(origin.x + bar_w, bottom), IM_COL32(30, 30, 36, 255), 4);
  // Window spans: observed part tinted blue, predicted part red, a bracket at each window's start.
  for (const auto& span : tl.timeline().windows()) {
    const float x0 = axis.x_at(span.start), xo = axis.x_at(span.observed_end), x1 = axis.x_at(span.end);
    const float band_top = top + 3 + (span.window % 2) * 4;
    draw->AddRectFilled(ImVec2(x0, band_top), ImVec2(xo, band_top + 3), color(render::kObservedColor, 140));
    draw->AddRectFilled(ImVec2(xo, band_top), ImVec2(x1, band_top + 3), color(render::kPredictedColor, 140));
    draw->AddLine(ImVec2(x0, top + 2), ImVec2(x0, bottom - 2), IM_COL32(150, 150, 160, 160), 1);
  }
  draw->AddLine(ImVec2(axis.x0, mid), ImVec2(axis.x1, mid), IM_COL32(80, 80, 90, 255));
  for (const auto& k : tl.timeline().ticks()) {
    const float tx = axis.x_at(k.time);
    if (k.waiting)  // decoded, no window yet: grey where its observation will be
      draw->AddLine(ImVec2(tx, top + 12), ImVec2(tx, mid - 2), IM_COL32(110, 110, 120, 255), 2);
    else if (k.is_future)
      draw->AddLine(ImVec2(tx, mid + 2), ImVec2(tx, bottom - 4), color(render::kPredictedColor), 2);
    else
      draw->AddLine(ImVec2(tx, top + 12), ImVec2(tx, mid - 2), color(render::kObservedColor), 2);
  }
  const float cx = axis.x_at(tl.time());
  draw->AddLine(ImVec2(cx, top), ImVec2(cx, bottom), color(render::kCurrentColor), 2);
  draw->AddTriangleFilled(ImVec2(cx - 5, top), ImVec2(cx + 5, top), ImVec2(cx, top + 7), color(render::kCurrentColor));
}

}  // namespace lfg::ui
