#include "ui/viewer_app.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "render/framebuffer.h"
#include "render/gl_api.h"
#include "ui/drop_target.h"
#include "ui/imgui_session.h"
#include "ui/viewer.h"
#include "ui/viewer_settings.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {

using Clock = std::chrono::steady_clock;

void write_screenshot(const cv::Mat& rgba, const std::filesystem::path& path) {
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  std::vector<uchar> bytes;
  std::string ext = path.extension().string();
  if (ext.empty()) ext = ".png";
  if (!cv::imencode(ext, bgr, bytes)) throw file_error(path.string(), "cannot encode an image of this type");
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

bool have_display() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (wayland && *wayland);
}

// Waits (drawing frames, so a window stays responsive) until the input is loaded; throws its error.
template <typename DrawFrame>
void wait_for_load(Viewer& viewer, DrawFrame&& draw_frame) {
  while (viewer.loading()) {
    draw_frame(1.0 / 30);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  draw_frame(1.0 / 30);  // takes the finished job
  if (!viewer.has_scene() && !viewer.last_error().empty()) throw Error(viewer.last_error());
}

}  // namespace

ViewerRunReport run_viewer(const ViewerRun& run) {
  const bool automation = !run.screenshot.empty();
  render::ContextKind kind = run.context;
  if (kind == render::ContextKind::Auto) kind = have_display() ? render::ContextKind::Window : render::ContextKind::Auto;
  if (kind != render::ContextKind::Window && !automation)
    throw Error("view: no display for a window (set DISPLAY, or use --screenshot FILE for an offscreen render)");

  std::unique_ptr<render::WindowContext> window;
  std::unique_ptr<render::GlContext> offscreen;
  if (kind == render::ContextKind::Window) {
    window = render::create_window_context("lfg4d view", run.width, run.height);
    glfwSwapInterval(automation ? 0 : 1);
  } else {
    offscreen = render::create_offscreen_context(kind);
  }
  ViewerRunReport report;
  report.context = (window ? window->info() : offscreen->info()).renderer;

  ViewerOptions options;
  options.load = run.load;
  ViewerSettings settings;
  if (!run.settings_file.empty()) settings = load_settings(run.settings_file);
  options.recent = settings.recent;
  options.wait_for_work = automation && run.wait_for_work;
  std::unique_ptr<render::Framebuffer> target;
  std::unique_ptr<ImGuiSession> session;
  if (window) {
    session = std::make_unique<ImGuiSession>(window->window());
  } else {
    session = std::make_unique<ImGuiSession>(nullptr, run.width, run.height);
    target = std::make_unique<render::Framebuffer>(run.width, run.height);
  }
  Viewer viewer(options);
  if (!run.settings_file.empty()) {
    viewer.state().layers = settings.layers;
    viewer.state().camera_mode = settings.camera_mode;
    viewer.panel_layout().restore(settings.panels);
  }
  if (window) install_drop_target(window->window(), &viewer);

  int fb_w = run.width, fb_h = run.height;
  auto draw_frame = [&](double dt) {
    if (window) glfwPollEvents();
    session->new_frame(dt);
    viewer.frame(dt);
    if (window) {
      window->framebuffer_size(&fb_w, &fb_h);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    } else {
      target->bind();
    }
    session->render(fb_w, fb_h);
  };

  if (!run.input.empty()) {
    viewer.open(run.input);
    if (automation) wait_for_load(viewer, draw_frame);
  }
  if (run.scene) viewer.show(run.scene);
  if (run.time >= 0 && viewer.has_scene()) viewer.state().timeline.seek(run.time);
  if (run.setup) run.setup(viewer.state());

  if (automation) {
    // Untimed warm-up until the layers are built, so the timed frames show (and measure) the whole scene.
    do {
      draw_frame(1.0 / 30);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    } while (viewer.busy());
    const auto start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    report.frames = std::max(1, run.frames);
    cv::Mat rgba;
    for (int i = 0; i < report.frames; ++i) {
      draw_frame(1.0 / 30);
      if (i + 1 == report.frames)  // the last frame, read before it is swapped away
        rgba = window ? render::read_pixels_rgba(0, 0, fb_w, fb_h) : target->read_rgba();
      else if (window)
        window->swap_buffers();
    }
    report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    report.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    write_screenshot(rgba, run.screenshot);
  } else {
    // Idle (nothing animating, no input queued or held, and a few frames drawn since the last event so
    // hover states settle), the loop sleeps until an event instead of drawing thousands of frames a
    // second; the timeout bounds how stale anything else (a status line) can get.
    constexpr int kSettleFrames = 3;
    constexpr double kIdleWaitSeconds = 0.5;
    uint64_t seen = session->events_seen();
    int settle = kSettleFrames;
    auto last = Clock::now();
    while (!window->should_close() && !viewer.state().quit_requested) {
      if (settle <= 0 && !viewer.animating() && !session->input_pending()) glfwWaitEventsTimeout(kIdleWaitSeconds);
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      draw_frame(dt);
      window->swap_buffers();
      ++report.frames;
      settle = session->events_seen() != seen ? kSettleFrames : settle - 1;
      seen = session->events_seen();
    }
  }
  if (!run.settings_file.empty()) {
    settings.layers = viewer.state().layers;
    // Looking through one frame's camera belongs to that scene; the next starts behind the ego car.
    const CameraMode mode = viewer.state().camera_mode;
    settings.camera_mode = mode == CameraMode::ThroughFrame ? CameraMode::FollowEgo : mode;
    settings.recent = viewer.recent();
    settings.panels = viewer.panel_layout().moved();
    try {
      save_settings(settings, run.settings_file);
    } catch (const Error& e) {
      spdlog::warn("viewer settings not saved: {}", e.what());
    }
  }
  report.points = viewer.scene_view().points_drawn();
  report.splats = viewer.scene_view().splats_drawn();
  return report;
}

}  // namespace lfg::ui
