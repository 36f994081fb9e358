#pragma once
// The ImGui context and its OpenGL3 backend (built from Debian's backend sources with lfg4d's GL
// loader), on a GLFW window or headless. Headless, the caller sets io.DisplaySize and feeds input
// (io.MousePos, io.MouseDown, io.KeysDown indexed by GLFW key codes, as the GLFW backend does). On a
// window, key, character, button and scroll events are queued (ui/input_queue.h) and fed to ImGui at
// most one press or release per key or button per frame, so no tap is lost.
#include <cstdint>

#include "ui/input_queue.h"

struct GLFWwindow;

namespace lfg::ui {

class ImGuiSession {
 public:
  // WINDOW: install the GLFW platform backend on it; nullptr: headless of WIDTH x HEIGHT.
  ImGuiSession(GLFWwindow* window, int width = 0, int height = 0);
  ~ImGuiSession();
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;

  void new_frame(double dt);
  // Queues an input event (the window's callbacks do; headless, tests and automation may): it reaches
  // ImGui in a later new_frame, at most one press or release per key or button per frame.
  void push(const InputEvent& event);
  // Input still queued for later frames, or a key or mouse button held down: keep drawing frames.
  bool input_pending() const;
  // Window events seen so far (any kind, cursor moves included): the caller draws a few frames after
  // each, then may wait for the next.
  uint64_t events_seen() const { return events_seen_; }
  // Renders the frame's draw data into the bound framebuffer of WIDTH x HEIGHT pixels (cleared first).
  void render(int width, int height);

 private:
  static void install_callbacks(GLFWwindow* window);

  GLFWwindow* window_;
  InputQueue queue_;
  uint64_t events_seen_ = 0;
};

}  // namespace lfg::ui
