#pragma once
// The interactive viewer as one object that draws a frame of UI per call: the 3D view, the timeline,
// the layers panel, the frame panel, progress of a background load, the export dialog and the help
// overlay. The caller owns the platform (a GLFW window, or an offscreen context in tests and
// `--screenshot`): it starts the ImGui frame (ui/imgui_session.h), calls frame(), then renders ImGui.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "splat/export_all.h"
#include "ui/background_job.h"
#include "ui/camera_controller.h"
#include "ui/gl_texture.h"
#include "ui/point_hover.h"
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

// A widget's box in display pixels, as the last frame laid it out.
struct ItemRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return (x0 + x1) / 2; }
  float cy() const { return (y0 + y1) / 2; }
};

// Fixed layout, in pixels of the ImGui display.
struct ViewerLayout {
  float left = 300;     // layers panel width
  float right = 340;    // frame panel width
  float bottom = 118;   // timeline height
};

class Viewer {
 public:
  explicit Viewer(ViewerOptions options);  // GL context current, ImGui context created
  ~Viewer();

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
  const ViewerLayout& layout() const { return layout_; }
  bool loading() const { return load_job_.running(); }
  // The running (or last finished) load's progress; nullptr before the first open().
  const Progress* load_progress() const { return load_job_.progress(); }
  bool has_scene() const { return scene_ != nullptr; }
  const LoadedScene* scene() const { return scene_.get(); }  // what is shown (while streaming: so far)
  bool busy() const;  // loading, or layers being rebuilt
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
  // The timeline bar's pixel span in the last frame (for tests that drag it).
  float timeline_x0() const { return bar_x0_; }
  float timeline_x1() const { return bar_x1_; }
  float timeline_y() const { return bar_y_; }
  // Where the last frame drew a named widget (buttons by their label, "frame image" for the frame
  // panel's picture), for tests that click them; nullptr when it was not drawn.
  const ItemRect* item_rect(const std::string& name) const;

 private:
  void poll_jobs();
  void handle_keys();
  void draw_view(float x, float y, float w, float h, double dt);
  void draw_timeline(float x, float y, float w, float h);
  void draw_layers_panel(float x, float y, float w, float h);
  void draw_frame_panel(float x, float y, float w, float h);
  void draw_frame_image(bool predicted);  // frame_texture_ across the panel, outlined when PREDICTED
  void draw_progress(float x, float w);  // over the 3D view at X, W wide
  void draw_export_dialog();
  void draw_help();
  void take_screenshot();
  void remember_item(const std::string& name);  // the last ImGui item's box, under NAME

  ViewerOptions options_;
  ViewerLayout layout_;
  ViewerState state_;
  std::shared_ptr<const LoadedScene> scene_;
  std::unique_ptr<SceneView> view_;
  CameraController controller_;
  render::Camera camera_;
  VisibleAt visible_;
  PointHover hover_;
  BackgroundJob<LoadedScene> load_job_;
  BackgroundJob<std::vector<splat::ExportedFile>> export_job_;
  BackgroundJob<std::string> screenshot_job_;
  std::vector<splat::ExportedFile> exported_;
  std::string error_, status_;
  // Frame panel
  ImageTexture frame_texture_;
  int frame_camera_ = -2;   // the scene camera frame_texture_ holds, or -2
  int frame_decoded_ = -1;  // the decoded frame it holds (index into decoded_), or -1
  FrameOverlay frame_overlay_ = FrameOverlay::None;
  // Dialogs
  bool show_export_ = false, show_open_ = false;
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
  Timeline current_timeline() const;  // of scene_ and decoded_
  std::vector<std::string> recent_;
  std::string export_dir_, open_path_;
  splat::ExportOptions export_options_;
  bool frame_pending_ = false;  // fit the orbit view to the scene once the view's size is known
  std::map<std::string, ItemRect> items_;
  float bar_x0_ = 0, bar_x1_ = 0, bar_y_ = 0;
  double fps_ = 0;
};

}  // namespace lfg::ui
