#include "ui/input_queue.h"

#include <set>
#include <utility>

namespace lfg::ui {

std::vector<InputEvent> InputQueue::take_frame() {
  constexpr int kRepeat = 2;  // GLFW_REPEAT: held, no change of state
  std::vector<InputEvent> frame;
  std::set<std::pair<InputEvent::Kind, int>> changed;
  while (!events_.empty()) {
    const InputEvent& e = events_.front();
    const bool transition =
        (e.kind == InputEvent::Kind::Key || e.kind == InputEvent::Kind::MouseButton) && e.action != kRepeat;
    if (transition && !changed.insert({e.kind, e.code}).second) break;
    frame.push_back(e);
    events_.pop_front();
  }
  return frame;
}

}  // namespace lfg::ui
