// Where the docked panels go (ui/panel_layout.h): the slots tile the display as the fixed layout did; a
// panel starts in its slot and follows it when the display changes size; once the user moves or resizes
// it, it stays there (ImGui is not told again, so a drag is not undone) until a reset; moved panels are
// what the settings save and restore.
#include <gtest/gtest.h>

#include "ui/panel_layout.h"

namespace lfg::ui {
namespace {

::testing::AssertionResult at(const PanelRect& r, const PanelRect& expected) {
  if (same_place(r, expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << r.x << ", " << r.y << ", " << r.w << " x " << r.h << "), expected ("
                                       << expected.x << ", " << expected.y << ", " << expected.w << " x "
                                       << expected.h << ")";
}

TEST(UiPanelLayout, TheSlotsTileTheDisplay) {
  const ViewerLayout sizes;  // 300 left, 340 right, 118 bottom
  EXPECT_TRUE(at(dock_slot(Dock::Left, 960, 420, sizes), {0, 0, 300, 302}));
  EXPECT_TRUE(at(dock_slot(Dock::Center, 960, 420, sizes), {300, 0, 320, 302}));
  EXPECT_TRUE(at(dock_slot(Dock::Right, 960, 420, sizes), {620, 0, 340, 302}));
  EXPECT_TRUE(at(dock_slot(Dock::Bottom, 960, 420, sizes), {0, 302, 960, 118}));
  EXPECT_TRUE(at(dock_slot(Dock::Floating, 960, 420, sizes), {}));
  // Too narrow for the columns: the 3D view keeps 64 pixels and the frame column moves right of it.
  EXPECT_TRUE(at(dock_slot(Dock::Center, 600, 420, sizes), {300, 0, 64, 302}));
  EXPECT_TRUE(at(dock_slot(Dock::Right, 600, 420, sizes), {364, 0, 340, 302}));
}

TEST(UiPanelLayout, ADockedPanelIsPlacedOnceAndFollowsItsSlot) {
  PanelLayout layout;
  const PanelRect slot{0, 0, 300, 302}, taller{0, 0, 300, 482};
  PanelLayout::Placement p = layout.place("Layers", slot);
  EXPECT_TRUE(p.apply) << "the first frame places the window";
  EXPECT_TRUE(at(p.rect, slot));
  layout.note("Layers", slot);
  p = layout.place("Layers", slot);
  EXPECT_FALSE(p.apply) << "a window where it belongs is left to ImGui, so a drag can move it";
  layout.note("Layers", slot);
  p = layout.place("Layers", taller);
  EXPECT_TRUE(p.apply) << "the display grew: the window follows its slot";
  EXPECT_TRUE(at(p.rect, taller));
  layout.note("Layers", taller);
  EXPECT_TRUE(layout.moved().empty());
}

TEST(UiPanelLayout, AMovedPanelStaysWhereTheUserPutItUntilAReset) {
  PanelLayout layout;
  const PanelRect slot{0, 0, 300, 302}, dragged{120, 40, 300, 302}, other_display{0, 0, 300, 482};
  layout.place("Layers", slot);
  layout.note("Layers", dragged);  // this frame's drag moved it
  PanelLayout::Placement p = layout.place("Layers", slot);
  EXPECT_FALSE(p.apply) << "ImGui has the window where the user put it";
  EXPECT_TRUE(at(p.rect, dragged));
  layout.note("Layers", dragged);
  p = layout.place("Layers", other_display);
  EXPECT_FALSE(p.apply) << "a moved panel does not follow its slot";
  ASSERT_EQ(layout.moved().count("Layers"), 1u);
  EXPECT_TRUE(at(layout.moved().at("Layers"), dragged));

  layout.reset();
  p = layout.place("Layers", other_display);
  EXPECT_TRUE(p.apply) << "a reset puts it back in its slot";
  EXPECT_TRUE(at(p.rect, other_display));
  EXPECT_TRUE(layout.moved().empty());
}

TEST(UiPanelLayout, ARestoredPanelStartsWhereAnEarlierRunLeftIt) {
  PanelLayout layout;
  const PanelRect saved{500, 60, 280, 200};
  layout.restore({{"Frame", saved}});
  const PanelLayout::Placement p = layout.place("Frame", {620, 0, 340, 302});
  EXPECT_TRUE(p.apply);
  EXPECT_TRUE(at(p.rect, saved));
  const PanelLayout::Placement docked = layout.place("Layers", {0, 0, 300, 302});
  EXPECT_TRUE(at(docked.rect, {0, 0, 300, 302})) << "panels not restored start in their slots";
  EXPECT_EQ(layout.moved().size(), 1u);
}

TEST(UiPanelLayout, RoundingByLessThanHalfAPixelIsNoMove) {
  PanelLayout layout;
  layout.place("Frame", {620.3f, 0, 340, 302.4f});
  layout.note("Frame", {620, 0, 340, 302});  // ImGui floors window positions
  EXPECT_TRUE(layout.moved().empty());
}

}  // namespace
}  // namespace lfg::ui
