// A file dropped on the real GLFW window opens in the viewer: the drop callback the viewer installs is
// called as GLFW calls it. Needs a display: without one, the test reruns itself under xvfb-run
// (skipped when xvfb-run is absent).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "recon/fusion/scene_io.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "ui/drop_target.h"
#include "ui/imgui_session.h"
#include "ui/viewer.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {
namespace fs = std::filesystem;

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

TEST(UiGlDropWindow, AFileDroppedOnTheWindowOpens) {
  if (!have_display()) {
    if (test::run_command("command -v xvfb-run") != 0) GTEST_SKIP() << "no display and no xvfb-run";
    std::string out;
    const int rc = test::run_command("xvfb-run -a -s '-screen 0 640x480x24' " + fs::read_symlink("/proc/self/exe").string() +
                                         " --gtest_filter=UiGlDropWindow.AFileDroppedOnTheWindowOpens",
                                     &out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("[  PASSED  ] 1 test"), std::string::npos) << out;
    return;
  }
  const fs::path scene_dir = test::scratch_dir("ui_gl_drop_window") / "scene";
  fusion::save_scene(test::make_two_window_scene(), scene_dir);
  auto window = render::create_window_context("lfg4d drop test", 640, 400, {}, false);
  ImGuiSession session(window->window());
  Viewer viewer(ViewerOptions{});
  install_drop_target(window->window(), &viewer);

  // What GLFW calls when files are dropped: the installed callback (read back, then put back).
  const GLFWdropfun callback = glfwSetDropCallback(window->window(), nullptr);
  ASSERT_NE(callback, nullptr);
  glfwSetDropCallback(window->window(), callback);
  const std::string path = scene_dir.string();
  const char* paths[] = {path.c_str()};
  callback(window->window(), 1, paths);
  // The drop starts opening it at once. Not `loading()`: the load runs on a worker, which may already
  // have finished a scene this small (a 2-core machine running tests in parallel did: CI, 370 tests).
  EXPECT_EQ(viewer.status(), "opening " + path);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (bool last = false; !last && std::chrono::steady_clock::now() < end;) {
    last = !viewer.loading();  // one more frame after the load finished takes its result
    glfwPollEvents();
    session.new_frame(1.0 / 30);
    viewer.frame(1.0 / 30);
    int w = 0, h = 0;
    window->framebuffer_size(&w, &h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    session.render(w, h);
    window->swap_buffers();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(viewer.has_scene()) << viewer.last_error();
  EXPECT_NE(viewer.status().find(path), std::string::npos) << viewer.status();
  install_drop_target(window->window(), nullptr);
  EXPECT_EQ(glfwSetDropCallback(window->window(), nullptr), nullptr);
}

}  // namespace
}  // namespace lfg::ui
