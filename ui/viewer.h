#pragma once
// The interactive viewer as one object that draws a frame of UI per call: its panels (ui/panel.h; by
// default the 3D view, the layers panel, the frame panel, the timeline, the measuring tool, progress of a
// background load, the export dialog and the help overlay), over the state, scene and background jobs they share. The
// caller owns the platform (a GLFW window, or an offscreen context in tests and `--screenshot`): it starts
// the ImGui frame (ui/imgui_session.h), calls frame(), then renders ImGui.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "splat/export_all.h"
#include "ui/background_job.h"
#include "ui/panel.h"
#include "ui/panel_layout.h"
#include "ui/scene_source.h"
#include "ui/scene_view.h"
#include "ui/viewer_state.h"

namespace lfg::ui {

struct ViewerOptions {
  SceneLoadOptions load;        // the pipeline's options (view's flags) and the model for clips
  bool wait_for_work = false;   // draw only finished layers and sorts (automation: deterministic frames)
  std::filesystem::path screenshot_dir = ".";  // where the screenshot button writes
  std::filesystem::path export_dir = "lfg4d-export";  // the export dialog's folder to start with
  std::vector<std::string> recent;  // files opened before, most recent first (the open dialog lists them)
};

class Viewer {
 public:
  explicit Viewer(ViewerOptions options);  // GL context current, ImGui context created; the default panels
  ~Viewer();

  // Adds PANEL, drawn each frame after those added before it (so over them where they overlap). Throws
  // lfg::Error when a panel of its name is there already (names key the remembered layout).
  void add_panel(std::unique_ptr<Panel> panel);

  // Starts loading PATH on a worker thread; the current scene stays on screen until it is ready.
  void open(const std::filesystem::path& path);
  // Shows an already loaded scene at once (tests, synthetic scenes, benchmarks).
  void show(LoadedScene scene);
  void show(std::shared_ptr<const LoadedScene> scene);
  // Files dropped on the window (the GLFW drop callback forwards here): opens the first one; the
  // status line says when others were ignored.
  void drop(const std::vector<std::string>& paths);
  // One UI frame: call between ImGui::NewFrame() and ImGui::Render(). Draws the 3D view offscreen.
  void frame(double dt);

  ViewerState& state() { return state_; }
  const ViewerLayout& layout() const { return layout_; }  // the docked panels' slot sizes
  // Where the docked panels are; the app saves and restores the ones the user moved (viewer_settings).
  PanelLayout& panel_layout() { return panel_layout_; }
  bool loading() const { return load_job_.running(); }
  // The running (or last finished) load's progress; nullptr before the first open().
  const Progress* load_progress() const { return load_job_.progress(); }
  bool has_scene() const { return scene_ != nullptr; }
  const LoadedScene* scene() const { return scene_.get(); }  // what is shown (while streaming: so far)
  bool busy() const;  // loading (or a load not shown yet), or layers being rebuilt
  // Frames change on their own (playing, loading, rebuilding, exporting, saving a screenshot): the
  // window loop keeps drawing; otherwise it may wait for input.
  bool animating() const;
  const std::string& last_error() const { return error_; }
  const std::string& status() const { return status_; }
  const std::vector<std::string>& recent() const { return recent_; }  // with this run's opens first
  const std::vector<splat::ExportedFile>& exported() const { return exported_; }
  bool exporting() const { return export_job_.running(); }
  bool saving_screenshot() const { return screenshot_job_.running(); }
  SceneView& scene_view() { return *view_; }
  const render::Camera& last_camera() const { return camera_; }
  // The timeline bar's pixel span in the last frame (for tests that drag it); 0 when it was not drawn.
  float timeline_x0() const;
  float timeline_x1() const;
  float timeline_y() const;
  // Where the last frame drew a named widget (buttons by their label, "frame image" for the frame
  // panel's picture), for tests that click them; nullptr when it was not drawn.
  const ItemRect* item_rect(const std::string& name) const;

 private:
  void poll_jobs();
  void handle_keys();
  void take_screenshot();

  ViewerOptions options_;
  ViewerLayout layout_;
  PanelLayout panel_layout_;
  std::vector<std::unique_ptr<Panel>> panels_;
  ViewerState state_;
  std::shared_ptr<const LoadedScene> scene_;
  uint64_t shown_generation_ = 0;  // bumped whenever another scene or more decoded frames are shown
  std::unique_ptr<SceneView> view_;
  render::Camera camera_;
  VisibleAt visible_;
  BackgroundJob<LoadedScene> load_job_;
  BackgroundJob<std::vector<splat::ExportedFile>> export_job_;  // named by the folder it writes
  BackgroundJob<std::string> screenshot_job_;
  std::vector<splat::ExportedFile> exported_;
  std::string error_, status_;
  // Streaming a clip while it is predicted: the loader thread leaves its decoded frames and the newest
  // partial scene here (one slot per open), the UI takes them. stream_: what this load has shown so
  // far; once anything is, later arrivals keep the cursor (and, after the first scene, the camera).
  struct PartialSlot {
    std::mutex mutex;
    std::shared_ptr<const Clip> decoded;
    std::shared_ptr<const LoadedScene> scene;
  };
  std::shared_ptr<PartialSlot> partial_ = std::make_shared<PartialSlot>();
  enum class Stream { None, Frames, Scene } stream_ = Stream::None;
  // The running load's decoded frames: waiting ticks on the timeline, pictures in the frame panel.
  std::shared_ptr<const Clip> decoded_;
  void show_decoded(std::shared_ptr<const Clip> frames);
  void show_streamed(std::shared_ptr<const LoadedScene> scene);
  Timeline current_timeline() const;  // of scene_ (and the other parts of its clip) and decoded_
  // A long clip in parts: loads the part holding the cursor's time once the cursor leaves the part
  // shown. The part shown stays on screen meanwhile (memory holds at most two parts); the camera, the
  // cursor and the measurements stay (every part is in the clip's one world).
  void follow_parts();
  int part_failed_ = -1;  // the part whose load failed last: not tried again until another is shown
  std::vector<std::string> recent_;
  bool frame_pending_ = false;  // fit the orbit view to the scene once the view's size is known
  std::map<std::string, ItemRect> items_;
};

}  // namespace lfg::ui
