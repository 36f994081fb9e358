#include "ui/viewer.h"

#include <imgui.h>

#include <chrono>
#include <ctime>
#include <set>
#include <opencv2/imgproc.hpp>

#include "recon/png_file.h"
#include "recon/error.h"
#include "ui/panels/export_dialog.h"
#include "ui/panels/frame_panel.h"
#include "ui/panels/help_overlay.h"
#include "ui/panels/layers_panel.h"
#include "ui/panels/measure_panel.h"
#include "ui/panels/progress_panel.h"
#include "ui/panels/timeline_panel.h"
#include "ui/panels/view_panel.h"
#include "ui/viewer_settings.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {

// GLFW key codes: what the GLFW backend (and the headless session) index io.KeysDown with.
int glfw_key(Key key) {
  switch (key) {
    case Key::Space: return GLFW_KEY_SPACE;
    case Key::Left: return GLFW_KEY_LEFT;
    case Key::Right: return GLFW_KEY_RIGHT;
    case Key::F: return GLFW_KEY_F;
    case Key::L: return GLFW_KEY_L;
    case Key::Equal: return GLFW_KEY_EQUAL;
    case Key::Minus: return GLFW_KEY_MINUS;
    case Key::P: return GLFW_KEY_P;
    case Key::C: return GLFW_KEY_C;
    case Key::R: return GLFW_KEY_R;
    case Key::F12: return GLFW_KEY_F12;
    case Key::H: return GLFW_KEY_H;
    case Key::F1: return GLFW_KEY_F1;
    case Key::M: return GLFW_KEY_M;
    case Key::Escape: return GLFW_KEY_ESCAPE;
    case Key::Q: return GLFW_KEY_Q;
  }
  return GLFW_KEY_UNKNOWN;
}

std::string exception_text(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const Cancelled&) {
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// The view's RGB as a PNG (on a worker thread: never file IO on the UI thread).
std::string write_screenshot(const cv::Mat& rgba, const std::filesystem::path& path) {
  cv::Mat rgb;
  cv::cvtColor(rgba, rgb, cv::COLOR_RGBA2RGB);
  write_png(path, rgb);
  return path.string();
}

}  // namespace

Viewer::Viewer(ViewerOptions options)
    : options_(std::move(options)), view_(std::make_unique<SceneView>()), recent_(options_.recent) {
  add_panel(std::make_unique<ViewPanel>());
  add_panel(std::make_unique<LayersPanel>());
  add_panel(std::make_unique<FramePanel>());
  add_panel(std::make_unique<TimelinePanel>());
  add_panel(std::make_unique<MeasurePanel>());
  add_panel(std::make_unique<ProgressPanel>());
  add_panel(std::make_unique<ExportDialog>(options_.export_dir));
  add_panel(std::make_unique<HelpOverlay>());
}

Viewer::~Viewer() {
  load_job_.stop();
  export_job_.stop();
  screenshot_job_.stop();
}

void Viewer::open(const std::filesystem::path& path) {
  error_.clear();
  part_failed_ = -1;  // a part of the clip before
  remember_recent(recent_, path);
  SceneLoadOptions load = options_.load;
  stream_ = Stream::None;
  decoded_.reset();
  partial_ = std::make_shared<PartialSlot>();  // what an earlier load still hands over goes to its own slot
  load.on_partial = [slot = partial_](std::shared_ptr<const LoadedScene> scene) {
    std::lock_guard<std::mutex> lock(slot->mutex);
    slot->scene = std::move(scene);  // the latest wins: the UI shows what is newest when it looks
  };
  load.on_decoded = [slot = partial_](const Clip& frames) {
    auto decoded = std::make_shared<const Clip>(frames);
    std::lock_guard<std::mutex> lock(slot->mutex);
    slot->decoded = std::move(decoded);
  };
  load_job_.start([path, load](Progress& p) { return load_input(path, load, p); },
                  path.filename().string());
}

void Viewer::add_panel(std::unique_ptr<Panel> panel) {
  for (const auto& p : panels_)
    if (std::string(p->name()) == panel->name()) throw Error(std::string("viewer: a second panel named ") + panel->name());
  panels_.push_back(std::move(panel));
}

Timeline Viewer::current_timeline() const {
  static const Scene4D no_scene;
  std::vector<TimelineTick> elsewhere;
  if (scene_ && scene_->parts) {
    std::set<int> listed;  // a frame two parts share is the later part's (PartsIndex::part_at)
    const auto& parts = scene_->parts->parts;
    for (int k = static_cast<int>(parts.size()) - 1; k >= 0; --k)
      for (size_t i = 0; i < parts[k].times.size(); ++i)
        if (k != scene_->part && listed.insert(parts[k].frame_index[i]).second)
          elsewhere.push_back({parts[k].times[i], parts[k].frame_index[i], false, -1, -1, true, k});
  }
  return Timeline::from_scene(scene_ ? scene_->scene : no_scene, decoded_.get(), elsewhere);
}

void Viewer::follow_parts() {
  if (!scene_ || !scene_->parts || load_job_.running()) return;
  const int wanted = scene_->parts->part_at(state_.timeline.time());
  if (wanted == scene_->part || wanted == part_failed_) return;
  part_failed_ = wanted;  // until it is shown
  stream_ = Stream::Scene;  // this clip is on screen: what the load brings keeps the camera and the cursor
  const auto dir = scene_->parts_dir;
  const auto index = scene_->parts;
  const SceneLoadOptions load = options_.load;
  load_job_.start([dir, index, wanted, load](Progress& p) { return load_part(dir, index, wanted, load, p); },
                  index->parts[wanted].dir);
  status_ = "loading part " + std::to_string(wanted) + " of " + std::to_string(index->parts.size()) + " (" +
            index->parts[wanted].dir + ")";
}

void Viewer::show_decoded(std::shared_ptr<const Clip> frames) {
  decoded_ = std::move(frames);
  ++shown_generation_;
  const double t = state_.timeline.time();
  if (stream_ == Stream::Scene) {  // a window came first: the frames it lacks join the timeline
    state_.timeline.set_timeline(current_timeline());
    state_.timeline.seek(t);
    return;
  }
  // The timeline is this clip's now: a scene opened before leaves the screen.
  scene_.reset();
  view_->set_scene(nullptr);
  state_.timeline.set_timeline(current_timeline());
  state_.timeline.seek(state_.timeline.timeline().start());
  state_.selection = {};
  state_.measure.clear();
  stream_ = Stream::Frames;
  status_ = "decoded " + std::to_string(decoded_->size()) + " frames of " + load_job_.name() +
            "; the 3D view comes with the model's first window";
}

void Viewer::show_streamed(std::shared_ptr<const LoadedScene> scene) {
  const double t = state_.timeline.time();
  if (stream_ == Stream::Scene) {  // later windows extend the same drive: the camera and the selection stay
    scene_ = std::move(scene);
    view_->set_scene(scene_);
    ++shown_generation_;  // camera indices change with the scene
    state_.timeline.set_timeline(current_timeline());
  } else {  // the first windows of a clip: shown like any scene (the camera fits it)
    show(std::move(scene));
  }
  if (stream_ != Stream::None) state_.timeline.seek(t);  // this clip was on the timeline already: the cursor stays
  stream_ = Stream::Scene;
}

void Viewer::show(LoadedScene scene) { show(std::make_shared<const LoadedScene>(std::move(scene))); }

void Viewer::show(std::shared_ptr<const LoadedScene> scene) {
  part_failed_ = -1;  // a part of the scene before
  scene_ = std::move(scene);
  view_->set_scene(scene_);
  state_.timeline.set_timeline(current_timeline());
  state_.timeline.seek(state_.timeline.timeline().start());
  state_.selection = {};
  state_.measure.clear();  // what was measured belongs to the scene before
  frame_pending_ = true;
  ++shown_generation_;
  status_ = "opened " + scene_->source;
}

void Viewer::drop(const std::vector<std::string>& paths) {
  if (paths.empty()) return;
  open(paths.front());
  status_ = paths.size() > 1 ? "dropped " + std::to_string(paths.size()) + " files; opening the first, " + paths.front()
                             : "opening " + paths.front();
}

const ItemRect* Viewer::item_rect(const std::string& name) const {
  const auto it = items_.find(name);
  return it == items_.end() ? nullptr : &it->second;
}

float Viewer::timeline_x0() const {
  const ItemRect* axis = item_rect(kTimelineAxis);
  return axis ? axis->x0 : 0;
}

float Viewer::timeline_x1() const {
  const ItemRect* axis = item_rect(kTimelineAxis);
  return axis ? axis->x1 : 0;
}

float Viewer::timeline_y() const {
  const ItemRect* axis = item_rect(kTimelineAxis);
  return axis ? axis->cy() : 0;
}

// A finished load counts until a frame has shown it (a part of a long clip can load within one frame).
bool Viewer::busy() const { return load_job_.running() || load_job_.done() || view_->busy(); }

bool Viewer::animating() const {
  return busy() || state_.timeline.clock().playing() || export_job_.running() || screenshot_job_.running() ||
         state_.exporting_video;
}

void Viewer::poll_jobs() {
  std::exception_ptr error;
  // What the loader handed over, also when it has just finished: a cancel right after a window still
  // shows that window.
  if (load_job_.running() || load_job_.done()) {
    std::shared_ptr<const Clip> decoded;
    std::shared_ptr<const LoadedScene> partial;
    {
      std::lock_guard<std::mutex> lock(partial_->mutex);
      decoded = std::move(partial_->decoded);
      partial = std::move(partial_->scene);
    }
    if (decoded) show_decoded(std::move(decoded));
    if (partial) {
      show_streamed(std::move(partial));
      status_ = "streaming " + scene_->source + ": the windows so far";
    }
  }
  if (load_job_.done()) {
    auto loaded = load_job_.take(&error);
    decoded_.reset();  // the load is over: no frame waits for the model any more
    if (loaded) {
      const bool streamed = stream_ == Stream::Scene;
      const bool other_part = streamed && scene_ && loaded->parts && loaded->part != scene_->part;
      if (other_part) state_.selection = {};  // an object of the part before is not this part's
      show_streamed(std::make_shared<const LoadedScene>(std::move(*loaded)));
      if (other_part) part_failed_ = -1;
      if (streamed) status_ = "opened " + scene_->source + (scene_->parts ? ", part " + std::to_string(scene_->part) : "");
    } else if (stream_ != Stream::None) {  // cancelled or failed: what was shown stays, less the waiting frames
      const double t = state_.timeline.time();
      state_.timeline.set_timeline(current_timeline());
      state_.timeline.seek(t);
    }
    stream_ = Stream::None;
    if (error) error_ = exception_text(error);
  }
  if (export_job_.done()) {
    auto files = export_job_.take(&error);
    if (files) {
      exported_ = std::move(*files);
      status_ = "exported " + std::to_string(exported_.size()) + " files to " + export_job_.name();
    }
    if (error) error_ = exception_text(error);
  }
  if (screenshot_job_.done()) {
    auto file = screenshot_job_.take(&error);
    if (file) status_ = "screenshot: " + *file;
    if (error) error_ = exception_text(error);
  }
}

void Viewer::handle_keys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;  // typing in a field is not a shortcut
  for (const auto& s : shortcuts()) {
    if (s.ctrl != io.KeyCtrl) continue;
    if (!ImGui::IsKeyPressed(glfw_key(s.key), s.action == Action::StepBack || s.action == Action::StepForward)) continue;
    if (s.key == Key::Escape && (state_.show_export || state_.show_open || !error_.empty())) {  // Esc closes a dialog first
      state_.show_export = state_.show_open = false;
      error_.clear();
      continue;
    }
    apply(s.action, state_);
  }
}

void Viewer::take_screenshot() {
  state_.screenshot_requested = false;
  const cv::Mat rgba = view_->read_rgba();
  if (rgba.empty()) return;
  char name[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(name, sizeof name, "lfg4d-%Y%m%d-%H%M%S.png", std::localtime(&now));
  const auto path = options_.screenshot_dir / name;
  screenshot_job_.start([rgba, path](Progress&) { return write_screenshot(rgba, path); }, "screenshot");
}

void Viewer::frame(double dt) {
  items_.clear();
  poll_jobs();
  handle_keys();
  state_.timeline.update(dt);
  follow_parts();
  visible_ = scene_ ? visible_at(scene_->scene, state_.timeline.time(), state_.timeline.preference(),
                                 state_.timeline.timeline().period())
                    : VisibleAt{};
  if (state_.reset_view_requested && scene_) {
    frame_pending_ = true;
    state_.camera_mode = CameraMode::Orbit;
    state_.reset_view_requested = false;
  }
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  PanelContext context{state_,
                       scene_,
                       decoded_,
                       shown_generation_,
                       visible_,
                       *view_,
                       camera_,
                       frame_pending_,
                       options_.wait_for_work,
                       load_job_,
                       export_job_,
                       exported_,
                       error_,
                       status_,
                       recent_,
                       [this](const std::filesystem::path& path) { open(path); },
                       panel_layout_,
                       layout_,
                       display.x,
                       display.y,
                       dt,
                       items_};
  for (const auto& panel : panels_) panel->draw(context);
  if (state_.screenshot_requested) take_screenshot();
}

}  // namespace lfg::ui
