#include "render/scene_frame_agreement.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/camera.h"
#include "render/color_maps.h"
#include "render/renderer.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"

namespace lfg::render {
namespace {

// One figure row: caption strip, then the frame, the drawn scene and the difference side by side.
cv::Mat figure_row(const cv::Mat& frame, const cv::Mat& drawn, const cv::Mat& covered, const metrics::FrameAgreement& f) {
  const int w = frame.cols, h = frame.rows;
  cv::Mat row(h + kFigureCaptionHeight, 3 * w, CV_8UC3, cv::Scalar(0, 0, 0));
  frame.copyTo(row(cv::Rect(0, kFigureCaptionHeight, w, h)));
  cv::Mat shown(frame.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  drawn.copyTo(shown, covered);
  shown.copyTo(row(cv::Rect(w, kFigureCaptionHeight, w, h)));
  cv::Mat picture(frame.size(), CV_8UC3, cv::mean(frame));
  drawn.copyTo(picture, covered);
  cv::Mat diff, grey;
  cv::absdiff(picture, frame, diff);
  cv::cvtColor(diff, grey, cv::COLOR_RGB2GRAY);
  cv::Mat heat = row(cv::Rect(2 * w, kFigureCaptionHeight, w, h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgb8 c = magma(grey.at<uint8_t>(y, x) / 128.0f);
      heat.at<cv::Vec3b>(y, x) = cv::Vec3b(c[0], c[1], c[2]);
    }
  char caption[128];
  std::snprintf(caption, sizeof caption, "frame %d  PSNR %.1f dB  coverage %.2f", f.frame_index, f.scene.psnr, f.coverage);
  cv::putText(row, caption, cv::Point(4, kFigureCaptionHeight - 5), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return row;
}

}  // namespace

metrics::PhotometricReport scene_frame_agreement(const Scene4D& scene, const splat::GaussianScene& gaussians,
                                                 const std::string& source, cv::Mat* figure) {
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
  const SceneScale scale = measure_scene(scene);
  const double period = frame_period(scene);
  StaticLayers fixed = build_static_layers(scene, &gaussians, options, Eigen::Vector3f::Zero(), scale);

  Renderer renderer;
  SceneLayers base;
  base.points.push_back(std::move(fixed.points));
  base.splats = std::move(fixed.splats);
  base.sky = fixed.sky;
  base.background = Eigen::Vector4f::Zero();  // transparent, so alpha is the coverage
  renderer.set_layers(base);

  // The scene through camera INDEX at its frame's time: un-premultiplied RGB and the covered mask.
  auto draw = [&](int index, cv::Mat& drawn, cv::Mat& covered) {
    const SceneCamera& c = scene.cameras[index];
    const VisibleAt visible = visible_at(scene, c.time, FramePreference::Observed, period);
    TimeLayers moving = build_time_layers(scene, &gaussians, options, visible, c.time, -1, scale);
    SceneLayers now;
    now.points.push_back(base.points.front());
    now.points.push_back(std::move(moving.points));
    now.background = base.background;
    now.sky = base.sky;
    renderer.set_layers_keeping_splats(now);
    renderer.set_dynamic_splats(moving.splats);
    try {
      metrics::split_rendering(
          renderer.render_image(camera_through_frame(c.cam_to_world, c.intrinsics, c.width, c.height, c.width, c.height)),
          drawn, covered);
    } catch (const Error& e) {  // the renderer's own words ("exceeds the GL limit") name no file
      throw file_error(source, "frame " + std::to_string(c.frame_index) + " cannot be drawn at its " +
                                   std::to_string(c.width) + "x" + std::to_string(c.height) + ": " + e.what());
    }
  };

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
    cv::Mat drawn, covered;
    draw(index, drawn, covered);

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
  if (figure) {
    // Drawn again rather than kept from the pass above, so memory stays one frame whatever the clip's length.
    std::vector<cv::Mat> rows;
    for (int k : report.worst) {
      const auto f = std::find_if(report.frames.begin(), report.frames.end(),
                                  [&](const metrics::FrameAgreement& a) { return a.frame_index == k; });
      cv::Mat drawn, covered;
      draw(observed.at(k), drawn, covered);
      rows.push_back(figure_row(scene.cameras[observed.at(k)].image, drawn, covered, *f));
    }
    if (!rows.empty()) cv::vconcat(rows, *figure);
  }
  return report;
}

}  // namespace lfg::render
