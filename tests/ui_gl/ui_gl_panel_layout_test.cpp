// The viewer's panels as objects: each default panel starts in its slot of the fixed layout; a panel the
// user drags by its title bar stays where it was dropped (and is what the settings save) until the help
// overlay's Reset layout puts it back; a new panel is one add_panel call, drawn and clickable like the rest.
#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "recon/error.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "tests/ui_gl/headless_viewer.h"

namespace lfg::ui {
namespace {
using test::HeadlessViewer;

#define REQUIRE_VIEWER(h) \
  if (!(h)) GTEST_SKIP() << "no OSMesa context"

// Panel NAME's window box in the last frame, or an empty box when it has none.
PanelRect window_box(const char* name) {
  const ImGuiWindow* w = ImGui::FindWindowByName(name);
  return w ? PanelRect{w->Pos.x, w->Pos.y, w->Size.x, w->Size.y} : PanelRect{};
}

::testing::AssertionResult in_slot(const char* name, Dock dock, const ViewerLayout& sizes) {
  const PanelRect r = window_box(name), slot = dock_slot(dock, HeadlessViewer::kWidth, HeadlessViewer::kHeight, sizes);
  if (same_place(r, slot)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << name << " at (" << r.x << ", " << r.y << ", " << r.w << " x " << r.h
                                       << "), its slot is (" << slot.x << ", " << slot.y << ", " << slot.w << " x "
                                       << slot.h << ")";
}

TEST(UiGlPanelLayout, TheDefaultPanelsStartInTheirSlots) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->idle();
  h->idle();
  EXPECT_TRUE(in_slot("3D view", Dock::Center, v.layout()));
  EXPECT_TRUE(in_slot("Layers", Dock::Left, v.layout()));
  EXPECT_TRUE(in_slot("Frame", Dock::Right, v.layout()));
  EXPECT_TRUE(in_slot("Timeline", Dock::Bottom, v.layout()));
  EXPECT_TRUE(v.panel_layout().moved().empty());
}

TEST(UiGlPanelLayout, ADraggedPanelStaysWhereItWasDroppedUntilResetLayout) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->idle();
  // Drag the layers panel by its title bar 100 pixels right and 50 down.
  h->step(150, 8, false);
  h->step(150, 8, true);
  for (int i = 1; i <= 5; ++i) h->step(150 + 20 * i, 8 + 10 * i, true);
  h->step(250, 58, false);
  for (int i = 0; i < 3; ++i) h->idle();
  const PanelRect moved = window_box("Layers");
  EXPECT_TRUE(same_place(moved, {100, 50, 300, 302})) << moved.x << ", " << moved.y;
  ASSERT_EQ(v.panel_layout().moved().count("Layers"), 1u);
  EXPECT_TRUE(same_place(v.panel_layout().moved().at("Layers"), moved));
  EXPECT_TRUE(in_slot("Frame", Dock::Right, v.layout())) << "the other panels stay docked";

  h->click("?");  // it moved with its panel
  h->idle();
  ASSERT_TRUE(v.state().show_help);
  h->click("Reset layout");
  h->idle();
  EXPECT_TRUE(in_slot("Layers", Dock::Left, v.layout()));
  EXPECT_TRUE(v.panel_layout().moved().empty());
}

// A panel of the test's own, added with one call.
class CounterPanel final : public Panel {
 public:
  explicit CounterPanel(int* clicks) : clicks_(clicks) {}
  const char* name() const override { return "Counter"; }
  void draw(PanelContext& context) override {
    ImGui::SetNextWindowPos(ImVec2(420, 120), ImGuiCond_Always);
    ImGui::Begin(name(), nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    if (ImGui::Button("Count")) ++*clicks_;
    context.remember_item("Count");
    ImGui::End();
  }

 private:
  int* clicks_;
};

TEST(UiGlPanelLayout, ANewPanelIsOneAddPanelCall) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  int clicks = 0;
  v.add_panel(std::make_unique<CounterPanel>(&clicks));
  h->idle();
  h->click("Count");
  EXPECT_EQ(clicks, 1);
  EXPECT_THROW(v.add_panel(std::make_unique<CounterPanel>(&clicks)), Error) << "two panels of one name";
}

}  // namespace
}  // namespace lfg::ui
