#pragma once
// Where the viewer's panels go. Each docked panel has a slot on the display (the layers on the left, the
// frame on the right, the timeline along the bottom, the 3D view between them); its window starts there
// and follows the slot when the display changes size. Once the user moves or resizes the window it stays
// where it was put, in this run and (through viewer_settings) the next, until the layout is reset.
// Debian's Dear ImGui (1.86) has no docking branch, so this is the whole of "docking": windows that start
// docked and may be moved away. Plain C++ (no ImGui), tested without a window.
#include <map>
#include <string>

namespace lfg::ui {

// Where a panel's slot is; Floating panels (dialogs, overlays) place themselves.
enum class Dock { Floating, Left, Right, Bottom, Center };

// A window's box in display pixels.
struct PanelRect {
  float x = 0, y = 0, w = 0, h = 0;
};
// Within half a pixel (ImGui rounds window positions down to whole pixels).
bool same_place(const PanelRect& a, const PanelRect& b);

// The slots' sizes, in pixels of the ImGui display.
struct ViewerLayout {
  float left = 300;     // layers panel width
  float right = 340;    // frame panel width
  float bottom = 118;   // timeline height
};

// DOCK's slot on a DISPLAY_W x DISPLAY_H display; Floating has none (an empty box).
PanelRect dock_slot(Dock dock, float display_w, float display_h, const ViewerLayout& sizes);

class PanelLayout {
 public:
  struct Placement {
    PanelRect rect;
    bool apply = false;  // tell ImGui; otherwise the window stays where ImGui has it, so a drag can move it
  };
  // Where panel NAME, whose slot is SLOT, goes this frame: where the user put it, else its slot. It is
  // applied in the first frame and whenever that place changes (the slot followed the display, a reset).
  Placement place(const std::string& name, const PanelRect& slot);
  // Where panel NAME's window is after this frame's input: away from where place() put it, the user moved
  // or resized it, and it stays there.
  void note(const std::string& name, const PanelRect& actual);

  // The panels the user moved or resized, by name (what viewer_settings saves).
  std::map<std::string, PanelRect> moved() const;
  // Puts panels where an earlier run left them (from viewer_settings); they move there in the next frame.
  void restore(const std::map<std::string, PanelRect>& moved);
  // Every panel back in its slot, from the next frame on.
  void reset();

 private:
  struct Entry {
    bool moved = false;
    PanelRect where;           // when moved: where the user put it
    bool applied = false;
    PanelRect applied_rect;    // what ImGui was last told, or the moved window's box
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace lfg::ui
