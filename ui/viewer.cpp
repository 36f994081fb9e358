#include "ui/viewer.h"

#include <imgui.h>

#include <chrono>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "ui/color_legend.h"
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

// PNG bytes of an RGBA image, written atomically (on a worker thread: never file IO on the UI thread).
std::string write_png(const cv::Mat& rgba, const std::filesystem::path& path) {
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw file_error(path.string(), "PNG encoding failed");
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
  return path.string();
}

}  // namespace

Viewer::Viewer(ViewerOptions options)
    : options_(std::move(options)), view_(std::make_unique<SceneView>()), recent_(options_.recent),
      export_dir_(options_.export_dir.string()) {
  export_options_.sequence = false;  // the slowest export; one click away in the dialog
}

Viewer::~Viewer() {
  load_job_.stop();
  export_job_.stop();
  screenshot_job_.stop();
}

void Viewer::open(const std::filesystem::path& path) {
  error_.clear();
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

Timeline Viewer::current_timeline() const {
  static const Scene4D no_scene;
  return Timeline::from_scene(scene_ ? scene_->scene : no_scene, decoded_.get());
}

void Viewer::show_decoded(std::shared_ptr<const Clip> frames) {
  decoded_ = std::move(frames);
  frame_decoded_ = -1;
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
  frame_camera_ = -2;
  stream_ = Stream::Frames;
  status_ = "decoded " + std::to_string(decoded_->size()) + " frames of " + load_job_.name() +
            "; the 3D view comes with the model's first window";
}

void Viewer::show_streamed(std::shared_ptr<const LoadedScene> scene) {
  const double t = state_.timeline.time();
  if (stream_ == Stream::Scene) {  // later windows extend the same drive: the camera and the selection stay
    scene_ = std::move(scene);
    view_->set_scene(scene_);
    frame_camera_ = -2;  // camera indices change with the scene
    state_.timeline.set_timeline(current_timeline());
  } else {  // the first windows of a clip: shown like any scene (the camera fits it)
    show(std::move(scene));
  }
  if (stream_ != Stream::None) state_.timeline.seek(t);  // this clip was on the timeline already: the cursor stays
  stream_ = Stream::Scene;
}

void Viewer::show(LoadedScene scene) { show(std::make_shared<const LoadedScene>(std::move(scene))); }

void Viewer::show(std::shared_ptr<const LoadedScene> scene) {
  scene_ = std::move(scene);
  view_->set_scene(scene_);
  state_.timeline.set_timeline(current_timeline());
  state_.timeline.seek(state_.timeline.timeline().start());
  state_.selection = {};
  frame_pending_ = true;
  frame_camera_ = -2;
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

void Viewer::remember_item(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  items_[name] = {a.x, a.y, b.x, b.y};
}

bool Viewer::busy() const { return load_job_.running() || view_->busy(); }

bool Viewer::animating() const {
  return busy() || state_.timeline.clock().playing() || export_job_.running() || screenshot_job_.running();
}

void Viewer::poll_jobs() {
  std::exception_ptr error;
  if (load_job_.running()) {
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
      show_streamed(std::make_shared<const LoadedScene>(std::move(*loaded)));
      if (streamed) status_ = "opened " + scene_->source;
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
      status_ = "exported " + std::to_string(exported_.size()) + " files to " + export_dir_;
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
    if (s.key == Key::Escape && (show_export_ || show_open_ || !error_.empty())) {  // Esc closes a dialog first
      show_export_ = show_open_ = false;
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
  screenshot_job_.start([rgba, path](Progress&) { return write_png(rgba, path); }, "screenshot");
}

void Viewer::frame(double dt) {
  fps_ = 0.9 * fps_ + 0.1 * (dt > 0 ? 1 / dt : 0);
  items_.clear();
  poll_jobs();
  handle_keys();
  state_.timeline.update(dt);
  visible_ = scene_ ? visible_at(scene_->scene, state_.timeline.time(), state_.timeline.preference(),
                                 state_.timeline.timeline().period())
                    : VisibleAt{};
  if (state_.reset_view_requested && scene_) {
    frame_pending_ = true;
    state_.camera_mode = CameraMode::Orbit;
    state_.reset_view_requested = false;
  }

  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float center_w = std::max(64.0f, display.x - layout_.left - layout_.right);
  const float center_h = std::max(64.0f, display.y - layout_.bottom);
  draw_view(layout_.left, 0, center_w, center_h, dt);
  draw_layers_panel(0, 0, layout_.left, display.y - layout_.bottom);
  draw_frame_panel(layout_.left + center_w, 0, layout_.right, display.y - layout_.bottom);
  draw_timeline(0, display.y - layout_.bottom, display.x, layout_.bottom);
  draw_progress(layout_.left, center_w);
  draw_export_dialog();
  draw_help();
  if (state_.screenshot_requested) take_screenshot();
}

void Viewer::draw_view(float x, float y, float w, float h, double dt) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("3D view", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();
  const int width = static_cast<int>(w), height = static_cast<int>(h);
  if (frame_pending_ && scene_) {
    controller_.frame_scene(scene_->scene, view_->scale(), w / h);
    frame_pending_ = false;
  }
  ImGui::InvisibleButton("view", ImVec2(w, h),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) controller_.drag_rotate(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
      controller_.drag_pan(io.MouseDelta.x, io.MouseDelta.y, height);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    const ImVec2 m = ImGui::GetMousePos();
    const render::Ray cursor = render::pixel_ray(camera_, m.x - x, m.y - y);  // the last frame's camera
    controller_.wheel(io.MouseWheel, &cursor);
  }
  if (state_.camera_mode == CameraMode::Fly && !io.WantTextInput) {
    const float step = controller_.move_speed() * static_cast<float>(dt);
    Eigen::Vector3f move = Eigen::Vector3f::Zero();
    if (ImGui::IsKeyDown(GLFW_KEY_W)) move.z() += step;
    if (ImGui::IsKeyDown(GLFW_KEY_S)) move.z() -= step;
    if (ImGui::IsKeyDown(GLFW_KEY_D)) move.x() += step;
    if (ImGui::IsKeyDown(GLFW_KEY_A)) move.x() -= step;
    if (ImGui::IsKeyDown(GLFW_KEY_E)) move.y() -= step;  // y points down: E rises
    if (ImGui::IsKeyDown(GLFW_KEY_Q)) move.y() += step;
    if (!move.isZero()) controller_.fly_move(move);
  }

  // A click (press and release without dragging) on a frustum flies through that frame's camera.
  const bool clicked = ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
                       io.MouseDragMaxDistanceSqr[0] < io.MouseDragThreshold * io.MouseDragThreshold;
  if (scene_ && clicked && state_.layers.cameras) {
    // Only the frustums on screen can be picked.
    const std::vector<int> drawn = render::drawn_cameras(scene_->scene, state_.layers, state_.timeline.time());
    std::vector<render::FrustumShape> frustums;
    for (const int i : drawn) {
      const SceneCamera& cam = scene_->scene.cameras[i];
      frustums.push_back({cam.cam_to_world, cam.intrinsics, cam.width, cam.height, view_->scale().frustum_depth});
    }
    const ImVec2 m = ImGui::GetMousePos();
    const int picked = render::pick_frustum(render::pixel_ray(camera_, m.x - x, m.y - y), frustums);
    if (picked >= 0) {
      const int hit = drawn[picked];
      const SceneCamera& cam = scene_->scene.cameras[hit];
      state_.selection.camera = hit;
      state_.timeline.clock().pause();
      state_.timeline.seek(cam.time);
      state_.timeline.set_preference(cam.is_future ? FramePreference::Predicted : FramePreference::Observed);
      visible_ = visible_at(scene_->scene, cam.time, state_.timeline.preference(), state_.timeline.timeline().period());
      state_.camera_mode = CameraMode::ThroughFrame;
      controller_.start_glide(0.6);
    }
  }

  const int cursor_camera = scene_ ? visible_.camera : -1;
  static const Scene4D empty_scene;
  camera_ = controller_.camera(state_.camera_mode, scene_ ? scene_->scene : empty_scene, cursor_camera, width, height, dt);
  view_->render(state_, visible_, state_.timeline.time(), camera_, options_.wait_for_work);

  // Hovering a point (not while dragging) says what it is.
  if (scene_ && ImGui::IsItemHovered() && !ImGui::IsItemActive()) {
    const ImVec2 m = ImGui::GetMousePos();
    hover_.show(scene_->scene, state_.layers, visible_, view_->scale(), camera_, m.x - x, m.y - y, state_.timeline.time());
  }

  ImDrawList* draw = ImGui::GetWindowDrawList();
  // The framebuffer's rows run bottom to top: flip v.
  draw->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(view_->texture())), ImVec2(x, y),
                 ImVec2(x + w, y + h), ImVec2(0, 1), ImVec2(1, 0));
  if (scene_ && state_.camera_mode == CameraMode::ThroughFrame && cursor_camera >= 0) {
    const SceneCamera& frame = scene_->scene.cameras[cursor_camera];
    if (frame.intrinsics.valid()) {  // bars beside the frame's picture (the controller letterboxes it)
      const Eigen::Vector4f r = render::frame_rect(frame.width, frame.height, width, height, render::FrameFit::Letterbox);
      const ImU32 bar = IM_COL32(0, 0, 0, 255);
      draw->AddRectFilled(ImVec2(x, y), ImVec2(x + r[0], y + h), bar);
      draw->AddRectFilled(ImVec2(x + r[2], y), ImVec2(x + w, y + h), bar);
      draw->AddRectFilled(ImVec2(x, y), ImVec2(x + w, y + r[1]), bar);
      draw->AddRectFilled(ImVec2(x, y + r[3]), ImVec2(x + w, y + h), bar);
    }
  }
  if (!scene_) {
    const char* hint = decoded_  ? "waiting for the model's first window"
                       : loading() ? "loading..."
                                   : "drop a clip, a scene folder or a prediction .npz here";
    const ImVec2 size = ImGui::CalcTextSize(hint);
    draw->AddText(ImVec2(x + (w - size.x) / 2, y + h / 2), IM_COL32(200, 200, 200, 255), hint);
  }
  char info[160];
  std::snprintf(info, sizeof info, "%s  |  %.0f fps  |  %zu points, %zu splats%s", kCameraModeNames[static_cast<int>(state_.camera_mode)],
                fps_, view_->points_drawn(), view_->splats_drawn(), view_->busy() ? "  |  updating layers" : "");
  // On a dark band of its own, so it reads over white points and bright sky.
  const ImVec2 at(x + 8, y + 6), size = ImGui::CalcTextSize(info);
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2), IM_COL32(0, 0, 0, 160), 3);
  draw->AddText(at, IM_COL32(230, 230, 230, 230), info);
  if (scene_) draw_color_legend(draw, ImVec2(x, y + h), state_.layers.color, 2 * view_->scale().extent);
  ImGui::End();
}

void Viewer::draw_progress(float x, float w) {
  if (!load_job_.running() && error_.empty()) return;
  // Inside the 3D view: the frame panel shows the clip's frames while it loads.
  ImGui::SetNextWindowPos(ImVec2(x + 20, 40), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(std::min(420.0f, w - 40), 0));
  // Titled for what it holds: a failure alone is an error, not work in progress.
  ImGui::Begin(load_job_.running() ? "Working" : "Error", nullptr,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
  if (load_job_.running()) {
    Progress* p = load_job_.progress();
    ImGui::Text("Opening %s", load_job_.name().c_str());
    ImGui::ProgressBar(static_cast<float>(p->fraction()), ImVec2(-1, 0), p->stage().c_str());
    const double eta = p->eta_seconds();
    if (eta >= 0)
      ImGui::Text("%.0f s elapsed, about %.0f s left", p->elapsed_seconds(), eta);
    else
      ImGui::Text("%.0f s elapsed", p->elapsed_seconds());
    if (ImGui::Button("Cancel")) load_job_.cancel();
    remember_item("Cancel");
  }
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 100, 255));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
    if (ImGui::Button("Dismiss")) error_.clear();
  }
  ImGui::End();
}

void Viewer::draw_help() {
  if (!state_.show_help) return;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin("Help", &state_.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2)) {
    // One row per action, its keys joined ("H or F1"), so the overlay fits a small window.
    const auto& table = shortcuts();
    for (size_t i = 0; i < table.size(); ++i) {
      bool first = true;
      std::string keys;
      for (size_t j = 0; j < table.size(); ++j)
        if (table[j].action == table[i].action) {
          if (j < i) first = false;
          keys += (keys.empty() ? "" : " or ") + std::string(table[j].label);
        }
      if (!first) continue;
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(keys.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(table[i].what);
    }
    const char* mouse[][2] = {{"left drag", "orbit (fly: look around)"},
                              {"right / middle drag", "pan"},
                              {"wheel", "zoom toward the cursor (fly: move forward)"},
                              {"click a frustum", "fly through that frame's camera"},
                              {"hover a point", "its class, confidence, distance and source frames"},
                              {"W A S D Q E", "move (fly mode)"},
                              {"drag the timeline", "scrub"},
                              {"drop a file", "open it"}};
    for (const auto& row : mouse) {
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
  }
  // Centred on the display, the overlay can cover the "?" that opened it: it closes itself too.
  if (ImGui::Button("Close")) state_.show_help = false;
  remember_item("Close help");
  ImGui::End();
}

}  // namespace lfg::ui
