#pragma once
// The viewer's state apart from GL objects: timeline, layer settings, camera mode, selection, the
// measuring tool, and the keyboard shortcuts that act on them. One table of shortcuts feeds both the
// key handling and the help overlay, so the overlay cannot drift from what the keys do.
#include <vector>

#include "render/layer_options.h"
#include "ui/measure_tool.h"
#include "ui/timeline_state.h"
#include "ui/view_settings.h"

namespace lfg::ui {

enum class Action {
  TogglePlay,
  StepBack,
  StepForward,
  ToggleFollow,
  ToggleLoop,
  Faster,
  Slower,
  ToggleSplats,
  CycleColor,
  ResetView,
  Screenshot,
  ToggleHelp,
  ToggleMeasure,
  Quit,  // closes the help overlay first when it is open
};

// Keys the viewer binds, independent of the windowing library.
enum class Key { Space, Left, Right, F, L, Equal, Minus, P, C, R, F12, H, F1, M, Escape, Q };

struct Shortcut {
  Key key;
  const char* label;  // as the help overlay prints it
  Action action;
  const char* what;
  bool ctrl = false;  // only with Ctrl held
};
const std::vector<Shortcut>& shortcuts();

// What the user has selected: a camera (frame) and an instance, -1 for none.
struct Selection {
  int camera = -1;
  int instance = -1;
};

struct ViewerState {
  TimelineState timeline;
  render::LayerOptions layers;
  CameraMode camera_mode = CameraMode::FollowEgo;  // a first picture from behind the ego car, as it drove
  CameraMode mode_before_follow = CameraMode::Orbit;
  FrameOverlay overlay = FrameOverlay::None;
  Selection selection;
  MeasureTool measure;  // clicks in the 3D view that measure, and what they measured
  bool show_help = false;
  bool show_open = false;    // the open field under the layers panel's buttons
  bool show_export = false;  // the export dialog
  bool exporting_video = false;  // the export dialog makes a video a few frames per UI frame
  // One-shot requests the window loop carries out (they need GL or the camera).
  bool reset_view_requested = false;
  bool screenshot_requested = false;
  bool quit_requested = false;  // the window loop closes the window
};

void apply(Action action, ViewerState& state);
// The action bound to KEY, or false when it is not bound.
bool action_for(Key key, Action* action);

}  // namespace lfg::ui
