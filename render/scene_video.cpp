#include "render/scene_video.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "recon/video_writer.h"
#include "render/renderer.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "render/view_lod.h"
#include "splat/lod_set.h"

namespace lfg::render {
namespace {

// The timeline burned into a video frame: "t = 3.20 s" bottom left over a bar of the clip's span,
// filled up to t, both outlined in black so they read on sky and on road.
void burn_timeline(cv::Mat& rgba, double t, double t0, double t1) {
  const double scale = rgba.rows / 720.0;
  const int margin = std::max(4, static_cast<int>(std::lround(16 * scale)));
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
  char text[32];
  std::snprintf(text, sizeof text, "t = %.2f s", t);
  const cv::Point at(margin, rgba.rows - 2 * margin - std::max(3, static_cast<int>(std::lround(6 * scale))));
  cv::putText(rgba, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.8 * scale, cv::Scalar(0, 0, 0, 255), thickness + 2, cv::LINE_AA);
  cv::putText(rgba, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.8 * scale, cv::Scalar(255, 255, 255, 255), thickness, cv::LINE_AA);
  // The bar at least 3 pixels thick: H.264 keeps colour at half resolution, which greys a thinner line.
  const int bar = std::max(3, static_cast<int>(std::lround(6 * scale)));
  const int y = rgba.rows - margin, x0 = margin, x1 = rgba.cols - margin;
  const int x = x0 + static_cast<int>(std::lround((x1 - x0) * (t1 > t0 ? (t - t0) / (t1 - t0) : 1.0)));
  cv::rectangle(rgba, cv::Rect(x0 - 1, y - bar / 2 - 1, x1 - x0 + 2, bar + 2), cv::Scalar(0, 0, 0, 255), cv::FILLED);
  cv::rectangle(rgba, cv::Rect(x0, y - bar / 2, x1 - x0, bar), cv::Scalar(110, 110, 110, 255), cv::FILLED);
  // The viewer's current-frame yellow up to t.
  cv::rectangle(rgba, cv::Rect(x0, y - bar / 2, x - x0, bar), cv::Scalar(255, 230, 80, 255), cv::FILLED);
}

}  // namespace

SceneVideoResult render_scene_video(const Scene4D& scene, const splat::GaussianScene& gaussians,
                                    const SceneVideoOptions& o, const std::filesystem::path& out,
                                    const std::function<bool(int, int, double)>& on_frame) {
  if (!(o.fps > 0) || !(o.fps <= 240)) throw Error("--fps must be within (0, 240]");
  if (o.duration < 0) throw Error("--duration must be 0 (the clip's own length) or more");
  const auto [t0, t1] = timeline_span(scene);
  const double duration = o.duration > 0 ? o.duration : t1 - t0;
  if (!(duration > 0)) throw Error("--video: the scene has no timeline to play; give --duration SECONDS");
  const int frames = std::max(1, static_cast<int>(std::lround(duration * o.fps)));
  const SceneScale scale = measure_scene(scene);
  const double period = frame_period(scene);

  Renderer renderer;
  StaticLayers fixed = build_static_layers(
      scene, &gaussians, o.layers, depth_origin(scene, visible_at(scene, t0, FramePreference::Observed, period), scale), scale);
  constexpr int kLodLevels = 4;
  const bool lod = o.lod_pixels > 0 && !fixed.splats.empty();
  const ViewLod view_lod(lod ? splat::lod_levels(fixed.splats, kLodLevels) : std::vector<splat::LodLevel>{});
  SceneLayers base;
  if (!lod) base.splats = std::move(fixed.splats);  // else chosen per frame
  renderer.set_layers(base);
  SceneVideoResult result;
  size_t drawn_splats = 0;
  H264Writer writer(out, o.width, o.height, o.fps);
  for (int i = 0; i < frames; ++i) {
    // The clip's span stretched over the video: first frame at t0, last at t1.
    const double u = frames > 1 ? static_cast<double>(i) / (frames - 1) : 0.0;
    const double t = t0 + (t1 - t0) * u;
    const VisibleAt visible = visible_at(scene, t, FramePreference::Observed, period);
    TimeLayers moving = build_time_layers(scene, &gaussians, o.layers, visible, t, -1, scale);
    SceneLayers drawn;
    drawn.points = {fixed.points, std::move(moving.points)};
    drawn.lines = std::move(moving.lines);
    drawn.images = std::move(moving.images);
    drawn.sky = fixed.sky;
    renderer.set_layers_keeping_splats(drawn);
    const Camera camera = path_camera(o.path, scene, t, u, o.width, o.height);
    if (lod) {
      std::vector<splat::Gaussian> splats = view_lod.select(camera, o.lod_pixels);
      splats.insert(splats.end(), moving.splats.begin(), moving.splats.end());
      renderer.set_dynamic_splats(splats);
    } else {
      renderer.set_dynamic_splats(moving.splats);
    }
    drawn_splats += renderer.splat_count();
    cv::Mat image = renderer.render_image(camera);
    if (o.timeline) burn_timeline(image, t, t0, t1);
    writer.write(image);
    if (on_frame && !on_frame(i + 1, frames, t)) return {};  // the writer removes its temporary file
  }
  writer.commit();
  result.frames = frames;
  result.splats_per_frame = drawn_splats / static_cast<size_t>(frames);
  result.points = renderer.point_count();
  result.encoder = writer.encoder_name();
  return result;
}

}  // namespace lfg::render
