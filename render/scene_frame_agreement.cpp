#include "render/scene_frame_agreement.h"

#include <algorithm>
#include <map>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "splat/init_from_scene.h"

namespace lfg::render {

metrics::PhotometricReport scene_frame_agreement(const Scene4D& scene, const std::string& source) {
  // The first observed camera of each frame, as frame:K picks it.
  std::map<int, int> observed;
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    const SceneCamera& c = scene.cameras[i];
    if (!c.is_future && !c.image.empty() && c.intrinsics.valid() && c.width > 0)
      observed.emplace(c.frame_index, static_cast<int>(i));
  }
  if (observed.empty()) throw file_error(source, "the scene keeps no observed frame's image to score against");
  const bool held_out = std::any_of(observed.begin(), observed.end(),
                                    [&](const auto& entry) { return scene.cameras[entry.second].held_out; });

  // `lfg4d render --camera frame:K`'s picture: splats, the default filters, no overlays.
  LayerOptions options;
  options.as_splats = true;
  options.cameras = options.trajectory = options.grid = options.instances = false;
  const splat::GaussianScene gaussians = splat::init_from_scene(scene);
  const SceneScale scale = measure_scene(scene);
  const double period = frame_period(scene);
  StaticLayers fixed = build_static_layers(scene, &gaussians, options, Eigen::Vector3f::Zero(), scale);

  Renderer renderer;
  SceneLayers base;
  base.points.push_back(std::move(fixed.points));
  base.splats = std::move(fixed.splats);
  base.background = Eigen::Vector4f::Zero();  // transparent, so alpha is the coverage
  renderer.set_layers(base);

  metrics::PhotometricReport report;
  report.source = source;
  report.held_out = held_out;
  const cv::Mat* previous = nullptr;
  for (const auto& [frame_index, index] : observed) {
    const SceneCamera& c = scene.cameras[index];
    if (held_out && !c.held_out) {
      previous = &c.image;
      continue;
    }
    const VisibleAt visible = visible_at(scene, c.time, FramePreference::Observed, period);
    TimeLayers moving = build_time_layers(scene, &gaussians, options, visible, c.time, -1, scale);
    SceneLayers now;
    now.points.push_back(base.points.front());
    now.points.push_back(std::move(moving.points));
    now.background = base.background;
    renderer.set_layers_keeping_splats(now);
    renderer.set_dynamic_splats(moving.splats);
    const cv::Mat rgba =
        renderer.render_image(camera_through_frame(c.cam_to_world, c.intrinsics, c.width, c.height, c.width, c.height));
    cv::Mat drawn, covered;
    metrics::split_rendering(rgba, drawn, covered);

    metrics::FrameAgreement f;
    f.frame_index = frame_index;
    f.time = c.time;
    f.coverage = static_cast<double>(cv::countNonZero(covered)) / static_cast<double>(covered.total());
    if (f.coverage >= metrics::kMinFrameCoverage) {
      f.scene = metrics::image_agreement(drawn, covered, c.image);
      if (previous && previous->size() == c.image.size()) {
        f.has_previous = true;
        f.previous = metrics::image_agreement(*previous, cv::Mat(covered.size(), CV_8UC1, cv::Scalar(255)), c.image);
      }
    }
    report.frames.push_back(f);
    report.width = c.width;
    report.height = c.height;
    previous = &c.image;
  }
  metrics::summarise(report);
  return report;
}

}  // namespace lfg::render
