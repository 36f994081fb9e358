#pragma once
// A panel of the viewer: one window of its UI (the 3D view, the layers, the timeline, a dialog...), one
// class in its own file under ui/panels/, registered with Viewer::add_panel. The viewer draws its panels
// in the order they were added, each frame; a panel keeps its own widgets' state, and reaches what the
// panels share (the state, the scene, the background jobs) through the PanelContext it is drawn with.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "recon/clip.h"
#include "recon/scene_at_time.h"
#include "render/camera.h"
#include "splat/export_all.h"
#include "ui/background_job.h"
#include "ui/panel_layout.h"
#include "ui/scene_source.h"
#include "ui/scene_view.h"
#include "ui/viewer_state.h"

namespace lfg::ui {

// A widget's box in display pixels, as the last frame laid it out.
struct ItemRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return (x0 + x1) / 2; }
  float cy() const { return (y0 + y1) / 2; }
};

// What the panels share in one frame. The viewer owns all of it and builds this view of it per frame.
struct PanelContext {
  ViewerState& state;
  const std::shared_ptr<const LoadedScene>& scene;  // what is shown (while streaming: so far), or null
  const std::shared_ptr<const Clip>& decoded;       // the running load's decoded frames, or null
  uint64_t shown_generation;  // changes with each scene or decoded frames shown: their indices are new
  VisibleAt& visible;         // what the cursor time shows (a click on a frustum moves the cursor)
  SceneView& view;
  render::Camera& camera;     // the 3D view's camera, as the view panel last set it
  bool& frame_scene;          // fit the orbit view to the scene once the view's size is known
  bool wait_for_work;         // draw only finished layers and sorts (automation: deterministic frames)
  BackgroundJob<LoadedScene>& load_job;
  BackgroundJob<std::vector<splat::ExportedFile>>& export_job;  // named by the folder it writes
  const std::vector<splat::ExportedFile>& exported;             // what the last export wrote
  std::string& error;         // the last failure, shown until dismissed
  const std::string& status;
  const std::vector<std::string>& recent;                       // opened before, most recent first
  std::function<void(const std::filesystem::path&)> open;       // starts loading a file
  PanelLayout& layout;
  ViewerLayout sizes;
  float display_w, display_h;
  double dt;                  // seconds since the last frame
  std::map<std::string, ItemRect>& items;

  bool loading() const { return load_job.running(); }
  PanelRect slot(Dock dock) const { return dock_slot(dock, display_w, display_h, sizes); }
  // The last ImGui item's box, under NAME (tests click widgets by name).
  void remember_item(const std::string& name);
};

class Panel {
 public:
  virtual ~Panel() = default;
  // Unique among the viewer's panels: a docked panel's window title and its key in the remembered layout.
  virtual const char* name() const = 0;
  // Where the default layout puts it; Floating panels (dialogs, overlays) place themselves.
  virtual Dock dock() const { return Dock::Floating; }
  // One frame of its window (nothing while it is closed).
  virtual void draw(PanelContext& context) = 0;
};

}  // namespace lfg::ui
