#pragma once
// The viewer driven headless for the ui_gl tests: an OSMesa context, a headless ImGui session and a
// framebuffer; each step() is one UI frame with the given mouse state, click() presses and releases on
// a widget the last frame drew. Only a machine without OSMesa skips: make_headless_viewer lets every
// other failure (the session, a shader, the viewer's constructor) through, so it fails the test.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <memory>
#include <thread>

#include "render/framebuffer.h"
#include "render/gl_context.h"
#include "ui/imgui_session.h"
#include "ui/viewer.h"

namespace lfg::test {

class HeadlessViewer {
 public:
  static constexpr int kWidth = 960, kHeight = 420;

  HeadlessViewer(std::unique_ptr<render::GlContext> context, ui::ViewerOptions options)
      : context_(std::move(context)),
        session_(nullptr, kWidth, kHeight),
        target_(kWidth, kHeight),
        viewer_(with_deterministic_frames(std::move(options))) {}

  void step(float x, float y, bool down, int key = -1) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(x, y);
    io.MouseDown[0] = down;
    if (key >= 0) io.KeysDown[key] = true;
    session_.new_frame(1.0 / 30);
    viewer_.frame(1.0 / 30);
    target_.bind();
    session_.render(kWidth, kHeight);
    if (key >= 0) io.KeysDown[key] = false;
  }
  void idle() { step(0, 0, false); }
  // One UI frame of DT seconds with whatever input was queued on the session (no mouse or key set).
  void frame(double dt) {
    session_.new_frame(dt);
    viewer_.frame(dt);
    target_.bind();
    session_.render(kWidth, kHeight);
  }
  ui::ImGuiSession& session() { return session_; }
  // Hovers, presses and releases on the widget NAME (ImGui buttons fire on release).
  void click(const std::string& name) {
    const ui::ItemRect* r = viewer_.item_rect(name);
    ASSERT_NE(r, nullptr) << "the last frame drew no widget named " << name;
    const float x = r->cx(), y = r->cy();
    step(x, y, false);
    step(x, y, true);
    step(x, y, false);
  }
  // Drags the window that holds the widget ITEM by its title bar (just above the widget) until its
  // left edge is at X, as a user moves a window off what they want to see.
  void drag_window_of(const std::string& item, float x) {
    const ui::ItemRect* r = viewer_.item_rect(item);
    ASSERT_NE(r, nullptr) << "the last frame drew no widget named " << item;
    const float grab_x = r->x0 + 40, grab_y = r->y0 - 16, shift = x - r->x0;
    step(grab_x, grab_y, false);
    for (int i = 0; i <= 10; ++i) step(grab_x + shift * i / 10, grab_y, true);
    step(grab_x + shift, grab_y, false);
  }
  // Draws frames until DONE() holds or SECONDS pass; returns whether it held.
  template <typename Done>
  bool step_until(Done&& done, double seconds = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
      if (std::chrono::steady_clock::now() > end) return false;
      idle();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }
  // Draws frames until the viewer's load finished and one more that takes its result.
  bool wait_for_load(double seconds = 120) {
    const bool finished = step_until([this] { return !viewer_.loading(); }, seconds);
    idle();
    return finished;
  }
  // step_until with the left button held down at (X, Y).
  template <typename Done>
  bool step_until_pressed(float x, float y, Done&& done, double seconds = 60) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
      if (std::chrono::steady_clock::now() > end) return false;
      step(x, y, true);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }
  cv::Mat picture() { return target_.read_rgba(); }  // RGBA, rows top to bottom
  ui::Viewer& viewer() { return viewer_; }

 private:
  static ui::ViewerOptions with_deterministic_frames(ui::ViewerOptions o) {
    o.wait_for_work = true;  // every frame shows finished layers: deterministic pictures
    return o;
  }
  std::unique_ptr<render::GlContext> context_;
  ui::ImGuiSession session_;
  render::Framebuffer target_;
  ui::Viewer viewer_;
};

// An OSMesa context, made current, or nullptr when this machine cannot make one (the caller skips).
inline std::unique_ptr<render::GlContext> make_osmesa_context_or_null() {
  try {
    return render::create_offscreen_context(render::ContextKind::OSMesa);
  } catch (const render::NoGlContext&) {
    return nullptr;
  }
}

// A headless viewer, or nullptr when no OSMesa context can be made (the caller skips). Anything that
// fails once the context exists throws.
inline std::unique_ptr<HeadlessViewer> make_headless_viewer(ui::ViewerOptions options = {}) {
  std::unique_ptr<render::GlContext> context = make_osmesa_context_or_null();
  if (!context) return nullptr;
  return std::make_unique<HeadlessViewer>(std::move(context), std::move(options));
}

}  // namespace lfg::test
