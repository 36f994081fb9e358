#include "ui/imgui_session.h"

#include <imgui.h>

#include "render/gl_api.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "imgui_impl_glfw.h"
#include "imgui_impl_opengl3.h"
#include "recon/error.h"

namespace lfg::ui {

ImGuiSession::ImGuiSession(GLFWwindow* window, int width, int height) : window_(window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember between runs
  ImGui::StyleColorsDark();
  if (window_) {
    if (!ImGui_ImplGlfw_InitForOpenGL(window_, true)) throw Error("ImGui: the GLFW backend failed to start");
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
  ImGui_ImplOpenGL3_Shutdown();
  if (window_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiSession::new_frame(double dt) {
  ImGui_ImplOpenGL3_NewFrame();
  if (window_) {
    ImGui_ImplGlfw_NewFrame();
  } else {
    ImGui::GetIO().DeltaTime = static_cast<float>(dt > 0 ? dt : 1.0 / 60);
  }
  ImGui::NewFrame();
}

void ImGuiSession::render(int width, int height) {
  ImGui::Render();
  glViewport(0, 0, width, height);
  glClearColor(0.06f, 0.06f, 0.07f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace lfg::ui
