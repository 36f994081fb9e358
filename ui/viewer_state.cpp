#include "ui/viewer_state.h"

namespace lfg::ui {

const std::vector<Shortcut>& shortcuts() {
  static const std::vector<Shortcut> table = {
      {Key::Space, "Space", Action::TogglePlay, "play / pause"},
      {Key::Left, "Left", Action::StepBack, "previous frame"},
      {Key::Right, "Right", Action::StepForward, "next frame"},
      {Key::F, "F", Action::ToggleFollow, "follow the ego car (again: back to the previous camera)"},
      {Key::L, "L", Action::ToggleLoop, "loop on / off"},
      {Key::Equal, "+", Action::Faster, "faster playback"},
      {Key::Minus, "-", Action::Slower, "slower playback"},
      {Key::P, "P", Action::ToggleSplats, "points / splats"},
      {Key::C, "C", Action::CycleColor, "next colour mode"},
      {Key::R, "R", Action::ResetView, "reset the view to the whole scene"},
      {Key::F12, "F12", Action::Screenshot, "screenshot of the 3D view (PNG in the current folder)"},
      {Key::H, "H", Action::ToggleHelp, "this help"},
      {Key::F1, "F1", Action::ToggleHelp, "this help"},
      {Key::M, "M", Action::ToggleMeasure, "measure: clicks in the 3D view pick points (distance, height, speed)"},
      {Key::Escape, "Esc", Action::Quit, "close the open dialog, else quit"},
      {Key::Q, "Ctrl+Q", Action::Quit, "quit", true},
  };
  return table;
}

bool action_for(Key key, Action* action) {
  for (const auto& s : shortcuts())
    if (s.key == key && !s.ctrl) {
      *action = s.action;
      return true;
    }
  return false;
}

void apply(Action action, ViewerState& state) {
  auto& clock = state.timeline.clock();
  switch (action) {
    case Action::Quit:
      if (state.show_help) state.show_help = false;
      else state.quit_requested = true;
      break;
    case Action::TogglePlay: clock.toggle(); break;
    case Action::StepBack: state.timeline.step(-1); break;
    case Action::StepForward: state.timeline.step(+1); break;
    case Action::ToggleFollow:
      if (state.camera_mode == CameraMode::FollowEgo) {
        state.camera_mode = state.mode_before_follow;
      } else {
        state.mode_before_follow = state.camera_mode;
        state.camera_mode = CameraMode::FollowEgo;
      }
      break;
    case Action::ToggleLoop: clock.set_loop(!clock.loop()); break;
    case Action::Faster: state.timeline.faster(); break;
    case Action::Slower: state.timeline.slower(); break;
    case Action::ToggleSplats: state.layers.as_splats = !state.layers.as_splats; break;
    case Action::CycleColor:
      state.layers.color = static_cast<render::PointColoring>((static_cast<int>(state.layers.color) + 1) % render::kPointColoringLabels.size());
      break;
    case Action::ResetView: state.reset_view_requested = true; break;
    case Action::ToggleMeasure: state.measure.active = !state.measure.active; break;
    case Action::Screenshot: state.screenshot_requested = true; break;
    case Action::ToggleHelp: state.show_help = !state.show_help; break;
  }
}

}  // namespace lfg::ui
