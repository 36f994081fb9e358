#include "ui/drop_target.h"

#include <string>
#include <vector>

#include "ui/viewer.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {

void install_drop_target(GLFWwindow* window, Viewer* viewer) {
  glfwSetWindowUserPointer(window, viewer);
  if (!viewer) {
    glfwSetDropCallback(window, nullptr);
    return;
  }
  glfwSetDropCallback(window, [](GLFWwindow* w, int count, const char** paths) {
    if (auto* target = static_cast<Viewer*>(glfwGetWindowUserPointer(w)))
      target->drop(std::vector<std::string>(paths, paths + count));
  });
}

}  // namespace lfg::ui
