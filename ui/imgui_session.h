#pragma once
// The ImGui context and its OpenGL3 backend (built from Debian's backend sources with lfg4d's GL
// loader), on a GLFW window or headless. Headless, the caller sets io.DisplaySize and feeds input
// (io.MousePos, io.MouseDown, io.KeysDown indexed by GLFW key codes, as the GLFW backend does).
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
  // Renders the frame's draw data into the bound framebuffer of WIDTH x HEIGHT pixels (cleared first).
  void render(int width, int height);

 private:
  GLFWwindow* window_;
};

}  // namespace lfg::ui
