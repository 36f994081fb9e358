#pragma once
// Window input in arrival order, handed to ImGui one transition per key or button per frame. Dear
// ImGui 1.86 reads a key as down or up once per frame, so a tap shorter than a frame (its press and
// release both between two frames) was lost: about 1 in 3 at 12 fps, nearly all at 1-6 fps. Queued,
// the press is seen in one frame and the release in the next. Plain C++ (GLFW's codes as ints).
#include <cstddef>
#include <deque>
#include <vector>

namespace lfg::ui {

struct InputEvent {
  enum class Kind { Key, Char, MouseButton, Scroll };
  Kind kind = Kind::Key;
  int code = 0;      // key or mouse button (GLFW codes); the code point for Char
  int scancode = 0;  // keys only
  int action = 0;    // GLFW_RELEASE 0, GLFW_PRESS 1, GLFW_REPEAT 2
  int mods = 0;
  double dx = 0, dy = 0;  // scroll offsets
};

class InputQueue {
 public:
  void push(const InputEvent& event) { events_.push_back(event); }
  // This frame's events, in order: up to, not including, the first event that would press or release
  // a key or button that an earlier event of this frame already pressed or released. The rest wait
  // for the next frames, in order.
  std::vector<InputEvent> take_frame();
  bool empty() const { return events_.empty(); }
  size_t size() const { return events_.size(); }

 private:
  std::deque<InputEvent> events_;
};

}  // namespace lfg::ui
