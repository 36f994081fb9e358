#include "ui/color_legend.h"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "render/color_maps.h"
#include "render/scene_layers.h"

namespace lfg::ui {
namespace {

ImU32 color(const render::Rgb8& c) { return IM_COL32(c[0], c[1], c[2], 255); }
ImU32 color(const render::Rgba8& c) { return IM_COL32(c[0], c[1], c[2], 255); }
constexpr ImU32 kText = IM_COL32(230, 230, 230, 240), kBand = IM_COL32(0, 0, 0, 160);

// Swatches with labels in one row.
void swatches(ImDrawList* draw, ImVec2 at, const std::vector<std::pair<ImU32, std::string>>& items) {
  float width = 8;
  for (const auto& [c, label] : items) width += 18 + ImGui::CalcTextSize(label.c_str()).x + 12;
  const float h = ImGui::GetTextLineHeight();
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 3), ImVec2(at.x + width, at.y + h + 3), kBand, 3);
  float x = at.x + 4;
  for (const auto& [c, label] : items) {
    draw->AddRectFilled(ImVec2(x, at.y + 2), ImVec2(x + 12, at.y + h - 2), c);
    draw->AddText(ImVec2(x + 18, at.y), kText, label.c_str());
    x += 18 + ImGui::CalcTextSize(label.c_str()).x + 12;
  }
}

// A colour bar from LOW to HIGH of MAP over [0, 1].
template <typename Map>
void bar(ImDrawList* draw, ImVec2 at, Map map, const std::string& low, const std::string& high) {
  const float h = ImGui::GetTextLineHeight(), lw = ImGui::CalcTextSize(low.c_str()).x,
              hw = ImGui::CalcTextSize(high.c_str()).x, length = 140;
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 3), ImVec2(at.x + lw + length + hw + 20, at.y + h + 3), kBand, 3);
  draw->AddText(at, kText, low.c_str());
  const float x0 = at.x + lw + 8;
  constexpr int kSteps = 28;
  for (int i = 0; i < kSteps; ++i) {
    const float a = x0 + length * i / kSteps, b = x0 + length * (i + 1) / kSteps;
    draw->AddRectFilled(ImVec2(a, at.y + 2), ImVec2(b, at.y + h - 2), color(map((i + 0.5f) / kSteps)));
  }
  draw->AddText(ImVec2(x0 + length + 8, at.y), kText, high.c_str());
}

}  // namespace

void draw_color_legend(ImDrawList* draw, ImVec2 bottom_left, render::PointColoring coloring, float depth_range) {
  const ImVec2 at(bottom_left.x + 10, bottom_left.y - ImGui::GetTextLineHeight() - 10);
  switch (coloring) {
    case render::PointColoring::Rgb:
    case render::PointColoring::Semantic: return;
    case render::PointColoring::Motion:
      swatches(draw, at, {{color(render::kMovingColor), "moving"}, {color(render::kStillColor), "static"}});
      return;
    case render::PointColoring::ObservedPredicted:
      swatches(draw, at, {{color(render::kObservedColor), "observed"}, {color(render::kPredictedColor), "predicted"}});
      return;
    case render::PointColoring::Confidence:
      bar(draw, at, render::magma, "confidence 0", "1");
      return;
    case render::PointColoring::Depth: {
      char far[48];
      std::snprintf(far, sizeof far, "%.3g units", depth_range);
      bar(draw, at, render::turbo, "distance from the ego 0", far);
      return;
    }
  }
}

}  // namespace lfg::ui
