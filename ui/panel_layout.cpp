#include "ui/panel_layout.h"

#include <algorithm>
#include <cmath>

namespace lfg::ui {

bool same_place(const PanelRect& a, const PanelRect& b) {
  return std::abs(a.x - b.x) < 0.5f && std::abs(a.y - b.y) < 0.5f && std::abs(a.w - b.w) < 0.5f &&
         std::abs(a.h - b.h) < 0.5f;
}

PanelRect dock_slot(Dock dock, float display_w, float display_h, const ViewerLayout& sizes) {
  // The 3D view keeps at least 64 x 64 pixels, on a display too small for that too (the frame column
  // then runs off its right edge, the view under the timeline).
  const float center_w = std::max(64.0f, display_w - sizes.left - sizes.right);
  const float center_h = std::max(64.0f, display_h - sizes.bottom);
  const float column_h = display_h - sizes.bottom;
  switch (dock) {
    case Dock::Left: return {0, 0, sizes.left, column_h};
    case Dock::Right: return {sizes.left + center_w, 0, sizes.right, column_h};
    case Dock::Bottom: return {0, display_h - sizes.bottom, display_w, sizes.bottom};
    case Dock::Center: return {sizes.left, 0, center_w, center_h};
    case Dock::Floating: break;
  }
  return {};
}

PanelLayout::Placement PanelLayout::place(const std::string& name, const PanelRect& slot) {
  Entry& e = entries_[name];
  const PanelRect target = e.moved ? e.where : slot;
  const bool apply = !e.applied || !same_place(target, e.applied_rect);
  e.applied = true;
  e.applied_rect = target;
  return {target, apply};
}

void PanelLayout::note(const std::string& name, const PanelRect& actual) {
  Entry& e = entries_[name];
  if (!e.applied || same_place(actual, e.applied_rect)) return;
  e.moved = true;
  e.where = e.applied_rect = actual;
}

std::map<std::string, PanelRect> PanelLayout::moved() const {
  std::map<std::string, PanelRect> out;
  for (const auto& [name, e] : entries_)
    if (e.moved) out[name] = e.where;
  return out;
}

void PanelLayout::restore(const std::map<std::string, PanelRect>& moved) {
  for (const auto& [name, rect] : moved) {
    Entry& e = entries_[name];
    e.moved = true;
    e.where = rect;
  }
}

void PanelLayout::reset() {
  for (auto& [name, e] : entries_) e.moved = false;
}

}  // namespace lfg::ui
