#include "ui/imgui_session.h"

#include <imgui.h>

#include "render/gl_api.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "imgui_impl_glfw.h"
#include "imgui_impl_opengl3.h"
#include "recon/error.h"

namespace lfg::ui {
namespace {

// The session whose window the GLFW callbacks serve: ImGui's context is one per process, and so is
// this session (the window's user pointer belongs to the drop target).
ImGuiSession* g_session = nullptr;

}  // namespace

void ImGuiSession::install_callbacks(GLFWwindow* window) {
  auto queue = [](const InputEvent& e) {
    if (g_session) g_session->push(e);
  };
  static decltype(queue) push = queue;
  glfwSetKeyCallback(window, [](GLFWwindow*, int key, int scancode, int action, int mods) {
    push({InputEvent::Kind::Key, key, scancode, action, mods, 0, 0});
  });
  glfwSetCharCallback(window, [](GLFWwindow*, unsigned int c) {
    push({InputEvent::Kind::Char, static_cast<int>(c), 0, 0, 0, 0, 0});
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow*, int button, int action, int mods) {
    push({InputEvent::Kind::MouseButton, button, 0, action, mods, 0, 0});
  });
  glfwSetScrollCallback(window, [](GLFWwindow*, double dx, double dy) {
    push({InputEvent::Kind::Scroll, 0, 0, 0, 0, dx, dy});
  });
  // Not state changes ImGui could miss: passed on at once, only counted.
  glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) {
    if (g_session) ++g_session->events_seen_;
  });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int focused) {
    if (g_session) ++g_session->events_seen_;
    ImGui_ImplGlfw_WindowFocusCallback(w, focused);
  });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int entered) {
    if (g_session) ++g_session->events_seen_;
    ImGui_ImplGlfw_CursorEnterCallback(w, entered);
  });
  glfwSetMonitorCallback(ImGui_ImplGlfw_MonitorCallback);
}

ImGuiSession::ImGuiSession(GLFWwindow* window, int width, int height) : window_(window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // where panels were moved is kept in the viewer's settings (ui/panel_layout.h)
  ImGui::StyleColorsDark();
  if (window_) {
    // The backend's own callbacks would apply each event as it comes, several per frame; ours queue them.
    if (!ImGui_ImplGlfw_InitForOpenGL(window_, false)) throw Error("ImGui: the GLFW backend failed to start");
    g_session = this;
    install_callbacks(window_);
  } else {
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    // The same key indices as the GLFW backend, so shortcuts read one set of codes.
    io.KeyMap[ImGuiKey_Tab] = GLFW_KEY_TAB;
    io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
    io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
    io.KeyMap[ImGuiKey_UpArrow] = GLFW_KEY_UP;
    io.KeyMap[ImGuiKey_DownArrow] = GLFW_KEY_DOWN;
    io.KeyMap[ImGuiKey_Space] = GLFW_KEY_SPACE;
    io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
    io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
    io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw Error("ImGui: the OpenGL3 backend failed to start");
}

ImGuiSession::~ImGuiSession() {
  if (g_session == this) g_session = nullptr;
  ImGui_ImplOpenGL3_Shutdown();
  if (window_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiSession::new_frame(double dt) {
  ImGui_ImplOpenGL3_NewFrame();
  if (window_) {
    for (const InputEvent& e : queue_.take_frame()) {
      switch (e.kind) {
        case InputEvent::Kind::Key: ImGui_ImplGlfw_KeyCallback(window_, e.code, e.scancode, e.action, e.mods); break;
        case InputEvent::Kind::Char: ImGui_ImplGlfw_CharCallback(window_, static_cast<unsigned>(e.code)); break;
        case InputEvent::Kind::MouseButton: ImGui_ImplGlfw_MouseButtonCallback(window_, e.code, e.action, e.mods); break;
        case InputEvent::Kind::Scroll: ImGui_ImplGlfw_ScrollCallback(window_, e.dx, e.dy); break;
      }
    }
    ImGui_ImplGlfw_NewFrame();
  } else {  // headless: the events go to ImGui's input state as the GLFW backend would put them
    ImGuiIO& io = ImGui::GetIO();
    for (const InputEvent& e : queue_.take_frame()) {
      switch (e.kind) {
        case InputEvent::Kind::Key:
          if (e.code >= 0 && e.code < static_cast<int>(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[e.code] = e.action != GLFW_RELEASE;
          break;
        case InputEvent::Kind::Char: io.AddInputCharacter(static_cast<unsigned>(e.code)); break;
        case InputEvent::Kind::MouseButton:
          if (e.code >= 0 && e.code < static_cast<int>(IM_ARRAYSIZE(io.MouseDown))) io.MouseDown[e.code] = e.action != GLFW_RELEASE;
          break;
        case InputEvent::Kind::Scroll:
          io.MouseWheelH += static_cast<float>(e.dx);
          io.MouseWheel += static_cast<float>(e.dy);
          break;
      }
    }
    io.DeltaTime = static_cast<float>(dt > 0 ? dt : 1.0 / 60);
  }
  ImGui::NewFrame();
}

void ImGuiSession::push(const InputEvent& event) {
  queue_.push(event);
  ++events_seen_;
}

bool ImGuiSession::input_pending() const {
  if (!queue_.empty()) return true;
  const ImGuiIO& io = ImGui::GetIO();
  for (bool down : io.KeysDown)
    if (down) return true;
  for (bool down : io.MouseDown)
    if (down) return true;
  return false;
}

void ImGuiSession::render(int width, int height) {
  ImGui::Render();
  glViewport(0, 0, width, height);
  glClearColor(0.06f, 0.06f, 0.07f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace lfg::ui
