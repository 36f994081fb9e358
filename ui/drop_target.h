#pragma once
// Files dropped on the viewer's GLFW window open in the viewer (Viewer::drop).
struct GLFWwindow;

namespace lfg::ui {

class Viewer;

// Installs the drop callback on WINDOW; VIEWER goes in the window's user pointer and must outlive it
// (or be uninstalled with install_drop_target(window, nullptr)).
void install_drop_target(GLFWwindow* window, Viewer* viewer);

}  // namespace lfg::ui
