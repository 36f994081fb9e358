// A GLFW window with a GL core context, for the viewer. GLFW's own error text explains failures (no
// display, no GLX, version refused).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "recon/error.h"
#include "render/gl_context.h"

namespace lfg::render {
namespace {

thread_local std::string last_glfw_error;

void init_glfw() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    glfwSetErrorCallback([](int, const char* text) { last_glfw_error = text ? text : "unknown"; });
    ok = glfwInit() == GLFW_TRUE;
    if (ok) std::atexit(glfwTerminate);
  });
  if (!ok) throw NoGlContext("GLFW: " + (last_glfw_error.empty() ? std::string("glfwInit failed") : last_glfw_error));
}

}  // namespace

WindowContext::WindowContext(GLFWwindow* window) : GlContext(ContextKind::Window), window_(window) {}
WindowContext::~WindowContext() { glfwDestroyWindow(window_); }

void WindowContext::bind() { glfwMakeContextCurrent(window_); }
void* WindowContext::proc_address(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }
void WindowContext::swap_buffers() { glfwSwapBuffers(window_); }
bool WindowContext::should_close() const { return glfwWindowShouldClose(window_); }
void WindowContext::framebuffer_size(int* width, int* height) const { glfwGetFramebufferSize(window_, width, height); }

std::unique_ptr<WindowContext> create_window_context(const std::string& title, int width, int height,
                                                     GlVersion version, bool visible) {
  init_glfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, version.major);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, version.minor);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  last_glfw_error.clear();
  GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window) throw NoGlContext("GLFW: " + (last_glfw_error.empty() ? std::string("no window") : last_glfw_error));
  std::unique_ptr<WindowContext> out(new WindowContext(window));
  out->make_current();
  return out;
}

}  // namespace lfg::render
