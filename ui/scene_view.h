#pragma once
// The 3D view: draws the loaded scene at the cursor time into an offscreen framebuffer the UI shows as
// an image. Two renderers: one holds the static cloud (rebuilt on a worker thread only when a filter or
// the colour mode changes), the other what changes with time (moving points, cameras, trajectory,
// instances, grid, the measuring tool's rulers over everything) and all splats, drawn over the first
// without clearing. The static splats are
// uploaded to it once per static build; with t only the moving splats are replaced. The first
// renderer's image (colour and depth) is kept and copied while neither the camera nor the static
// layers change, so playback with a still camera does not draw the static cloud again each frame.
#include <memory>
#include <opencv2/core.hpp>

#include "render/framebuffer.h"
#include "render/renderer.h"
#include "ui/background_job.h"
#include "render/scene_layers.h"
#include "ui/scene_source.h"
#include "ui/viewer_state.h"

namespace lfg::ui {

// Splats drawn per frame while the view moves (a level of detail: every k-th splat, each sqrt(k)
// times larger; render::DrawOptions::splat_stride). On this project's software-GL machines 1 M
// splats draw at about 1 fps; a third of them keeps a drag interactive.
inline constexpr size_t kInteractiveSplats = 300000;

class SceneView {
 public:
  SceneView();  // a GL context must be current
  ~SceneView();
  void set_scene(std::shared_ptr<const LoadedScene> scene);
  const render::SceneScale& scale() const { return scale_; }

  // Brings the layers up to date with STATE at time T (VISIBLE) and draws with CAMERA into the view's
  // framebuffer (resized to the camera's size). WAIT_FOR_WORK: wait for the static layers and the splat
  // sort instead of drawing with the previous ones (screenshots for automation).
  void render(const ViewerState& state, const VisibleAt& visible, double t, const render::Camera& camera,
              bool wait_for_work);
  unsigned texture() const;  // GL name of the colour attachment (rows bottom to top)
  cv::Mat read_rgba() const;  // the last drawn view, rows top to bottom
  bool busy() const { return static_job_.running(); }
  size_t points_drawn() const;
  size_t splats_drawn() const;
  double last_sort_ms() const { return time_renderer_->last_sort_ms(); }

 private:
  void refresh_static(const ViewerState& state, const VisibleAt& visible, bool wait);
  void refresh_time(const ViewerState& state, const VisibleAt& visible, double t);

  std::shared_ptr<const LoadedScene> scene_;
  render::SceneScale scale_;
  Eigen::Vector3f up_{0, -1, 0};  // the scene's up (ui/measure.h): what the rulers' ticks lie across
  std::unique_ptr<render::Renderer> static_renderer_, time_renderer_;
  std::unique_ptr<render::Framebuffer> target_, static_target_;
  struct StaticImageKey;
  std::unique_ptr<StaticImageKey> static_drawn_;  // what static_target_ shows
  BackgroundJob<render::StaticLayers> static_job_;
  std::vector<splat::Gaussian> static_splats_;  // built, not yet uploaded to time_renderer_
  // What the uploaded layers were built from, to rebuild only on change.
  struct StaticKey;
  struct TimeKey;
  std::unique_ptr<StaticKey> static_built_, static_pending_;
  std::unique_ptr<TimeKey> time_built_;
  uint64_t static_generation_ = 0;
  uint64_t time_static_generation_ = ~0ull;  // the static build whose splats time_renderer_ holds
  Eigen::Matrix4f last_view_projection_ = Eigen::Matrix4f::Zero();  // the camera of the last frame drawn
};

}  // namespace lfg::ui
