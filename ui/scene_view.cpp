#include "ui/scene_view.h"

#include <tuple>

#include "render/point_order.h"
#include "ui/ruler.h"

namespace lfg::ui {

// Everything the static layers depend on.
struct SceneView::StaticKey {
  render::LayerOptions layers;
  int depth_camera = -1;  // only in depth mode: depth is measured from the ego camera
  bool operator==(const StaticKey& o) const {
    const auto& a = layers;
    const auto& b = o.layers;
    return std::tie(a.static_cloud, a.predicted_cloud, a.as_splats, a.color, a.point_size, a.splat_scale, a.sky,
                    depth_camera) == std::tie(b.static_cloud, b.predicted_cloud, b.as_splats, b.color,
                                              b.point_size, b.splat_scale, b.sky, o.depth_camera) &&
           a.same_filter(b);
  }
};

// Everything the time layers depend on.
struct SceneView::TimeKey {
  render::LayerOptions layers;
  int camera = -1, dynamic_frame = -1, selected = -1;
  std::vector<int> poses;
  double t = 0;  // only when moving splats or boxes are interpolated between poses
  uint64_t static_generation = 0;
  uint64_t rulers = 0;  // the measuring tool's generation
  bool operator==(const TimeKey& o) const {
    const auto& a = layers;
    const auto& b = o.layers;
    return std::tie(a.dynamic, a.as_splats, a.cameras, a.trajectory, a.instances, a.grid, a.color, a.point_size,
                    a.splat_scale, camera, dynamic_frame, selected, poses, t, static_generation, rulers) ==
               std::tie(b.dynamic, b.as_splats, b.cameras, b.trajectory, b.instances, b.grid, b.color,
                        b.point_size, b.splat_scale, o.camera, o.dynamic_frame, o.selected, o.poses, o.t,
                        o.static_generation, o.rulers) &&
           a.same_filter(b);
  }
};

// What the kept image of the static layers depends on.
struct SceneView::StaticImageKey {
  uint64_t static_generation = 0;
  Eigen::Matrix4f view_projection;
  int width = 0, height = 0;
  bool operator==(const StaticImageKey& o) const {
    return static_generation == o.static_generation && view_projection == o.view_projection && width == o.width &&
           height == o.height;
  }
};

SceneView::SceneView()
    : static_renderer_(std::make_unique<render::Renderer>()), time_renderer_(std::make_unique<render::Renderer>()) {}

SceneView::~SceneView() { static_job_.stop(); }

void SceneView::set_scene(std::shared_ptr<const LoadedScene> scene) {
  static_job_.stop();
  scene_ = std::move(scene);
  scale_ = scene_ ? render::measure_scene(scene_->scene) : render::SceneScale{};
  up_ = scene_ ? scene_up(scene_->scene) : Eigen::Vector3f(0, -1, 0);
  static_built_.reset();
  static_pending_.reset();
  time_built_.reset();
  static_splats_.clear();
  static_renderer_->set_layers({});
  time_renderer_->set_layers({});
  ++static_generation_;
}

void SceneView::refresh_static(const ViewerState& state, const VisibleAt& visible, bool wait) {
  StaticKey key{state.layers, state.layers.color == render::PointColoring::Depth ? visible.camera : -1};
  if (static_job_.done()) {
    std::exception_ptr error;
    auto built = static_job_.take(&error);
    if (built) {
      render::SceneLayers layers;
      layers.points.push_back(std::move(built->points));
      layers.sky = built->sky;
      static_renderer_->set_layers(layers);
      static_splats_ = std::move(built->splats);
      static_built_ = std::move(static_pending_);
      ++static_generation_;
    }
  }
  const bool current = (static_built_ && *static_built_ == key) || (static_pending_ && *static_pending_ == key);
  if (!current && !static_job_.running()) {
    static_pending_ = std::make_unique<StaticKey>(key);
    const Eigen::Vector3f origin = render::depth_origin(scene_->scene, visible, scale_);
    static_job_.start(
        [scene = scene_, layers = state.layers, origin, scale = scale_](Progress&) {
          render::StaticLayers built = render::build_static_layers(scene->scene, &scene->splats, layers, origin, scale);
          render::order_for_locality(built.points);  // here, not in the upload on the UI thread
          return built;
        },
        "static layers");
  }
  // A job may already have finished here (a fast build, or a busy machine that ran the worker first):
  // done() then, not running(), and its result must still be taken before drawing.
  if (wait && (static_job_.running() || static_job_.done())) {
    while (!static_job_.done()) std::this_thread::yield();
    refresh_static(state, visible, false);
  }
}

void SceneView::refresh_time(const ViewerState& state, const VisibleAt& visible, double t) {
  TimeKey key;
  key.layers = state.layers;
  key.camera = visible.camera;
  key.dynamic_frame = visible.dynamic_frame;
  key.selected = state.selection.camera;
  for (const auto& v : visible.instances) key.poses.push_back(v.pose);
  // Moving splats and instance boxes are placed at poses interpolated to t.
  if ((state.layers.as_splats && !scene_->splats.objects.empty()) || (state.layers.instances && !visible.instances.empty()))
    key.t = t;
  key.static_generation = static_generation_;
  key.rulers = state.measure.generation();
  if (time_built_ && *time_built_ == key) return;
  // The static splats go to the GPU once per static build and stay there; only the moving ones change
  // with t. The renderer sorts both together, so they blend in one far-to-near order.
  if (time_static_generation_ != static_generation_) {
    render::SceneLayers static_splats;
    static_splats.splats = std::move(static_splats_);
    static_splats_.clear();
    time_renderer_->set_layers(static_splats);
    time_static_generation_ = static_generation_;
  }
  render::TimeLayers built = render::build_time_layers(scene_->scene, &scene_->splats, state.layers, visible, t,
                                       state.selection.camera, scale_);
  render::SceneLayers layers;
  layers.points.push_back(std::move(built.points));
  layers.lines = std::move(built.lines);
  add_rulers(state.measure, scene_->scene, up_, 0.2f * scale_.frustum_depth, layers.overlay);
  layers.images = std::move(built.images);
  time_renderer_->set_layers_keeping_splats(layers);
  time_renderer_->set_dynamic_splats(built.splats);
  time_built_ = std::make_unique<TimeKey>(std::move(key));
}

void SceneView::render(const ViewerState& state, const VisibleAt& visible, double t, const render::Camera& camera,
                       bool wait_for_work) {
  if (!target_ || target_->width() != camera.width || target_->height() != camera.height) {
    target_ = std::make_unique<render::Framebuffer>(camera.width, camera.height);
    static_target_ = std::make_unique<render::Framebuffer>(camera.width, camera.height);
    static_drawn_.reset();
  }
  if (scene_) {
    refresh_static(state, visible, wait_for_work);
    refresh_time(state, visible, t);
  }
  const render::Viewport viewport{0, 0, camera.width, camera.height};
  StaticImageKey key{static_generation_, camera.view_projection(), camera.width, camera.height};
  if (!static_drawn_ || !(*static_drawn_ == key)) {
    static_target_->bind();
    static_renderer_->draw(camera, viewport, {true, wait_for_work});
    static_drawn_ = std::make_unique<StaticImageKey>(std::move(key));
  }
  static_target_->copy_to(*target_);
  // While the view moves, splats draw at a level of detail that keeps the frame interactive; the
  // first frame after it stops (the app draws a few before it waits) is whole again, and so is every
  // frame that waits for work (screenshots, tests).
  const bool moving = !camera.view_projection().isApprox(last_view_projection_) && !wait_for_work;
  last_view_projection_ = camera.view_projection();
  const size_t splats = time_renderer_->splat_count();
  const int stride = moving ? static_cast<int>((splats + kInteractiveSplats - 1) / kInteractiveSplats) : 1;
  time_renderer_->draw(camera, viewport, {false, wait_for_work, std::max(1, stride)});
}

unsigned SceneView::texture() const { return target_ ? target_->color_texture() : 0; }

cv::Mat SceneView::read_rgba() const {
  if (!target_) return {};
  target_->bind();
  return target_->read_rgba();
}

size_t SceneView::points_drawn() const { return static_renderer_->point_count() + time_renderer_->point_count(); }
size_t SceneView::splats_drawn() const { return time_renderer_->splats_drawn(); }

}  // namespace lfg::ui
