#pragma once
// Runs the viewer: in a GLFW window until it is closed, or for a fixed number of frames ending in a
// screenshot (automation; offscreen through OSMesa/EGL when there is no display).
#include <filesystem>
#include <functional>
#include <memory>

#include "render/gl_context.h"
#include "ui/scene_source.h"
#include "ui/viewer_state.h"

namespace lfg::ui {

struct ViewerRun {
  std::filesystem::path input;       // empty: start with nothing open
  std::filesystem::path screenshot;  // set: render FRAMES frames, write the last one, quit
  int frames = 3;
  int width = 1280, height = 800;
  double time = -1;                  // cursor time to start at (seconds; negative: the start)
  // Window: a GLFW window; OSMesa / Egl: offscreen (screenshot only); Auto: a window when there is a
  // display, else offscreen.
  render::ContextKind context = render::ContextKind::Auto;
  SceneLoadOptions load;                          // how predictions and clips are fused, and the model
  std::shared_ptr<const LoadedScene> scene;       // shown instead of opening INPUT (benchmarks)
  std::function<void(ViewerState&)> setup;        // adjusts the state before the first timed frame
  bool wait_for_work = true;                      // screenshot mode: draw only finished layers and sorts
  // Interactive runs: the layer options, camera mode, recent files and moved panels are read from here at
  // the start and written back at the end (ui/viewer_settings.h); empty: neither (automation stays
  // reproducible).
  std::filesystem::path settings_file;
};

struct ViewerRunReport {
  int frames = 0;          // frames drawn after the scene was loaded
  double seconds = 0;      // wall time of those frames
  double cpu_seconds = 0;  // CPU time of the whole process (all threads, llvmpipe's included) meanwhile
  size_t points = 0, splats = 0;
  std::string context;     // what GL ran on
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

// Throws lfg::Error when no GL context can be made, the input cannot be opened (screenshot mode), or
// the screenshot cannot be written.
ViewerRunReport run_viewer(const ViewerRun& run);

}  // namespace lfg::ui
