#include "render/scene_video.h"

#include <cmath>
#include <cstdio>
#include <tuple>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/gl_api.h"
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

struct SceneVideo::State {
  const Scene4D& scene;
  const splat::GaussianScene& gaussians;
  SceneVideoOptions options;
  double t0 = 0, t1 = 0, period = 0;
  int total = 0, first = 0;  // frames of the whole video, and this scene's first
  SceneScale scale;
  Renderer renderer;
  StaticLayers fixed;
  std::unique_ptr<ViewLod> lod;  // null: every static splat stays on the GPU from the start
  std::unique_ptr<H264Writer> own_writer;  // null: the caller's
  H264Writer& writer;
  size_t drawn_splats = 0;

  State(const Scene4D& s, const splat::GaussianScene& g, const SceneVideoOptions& o, std::unique_ptr<H264Writer> own,
        H264Writer& w)
      : scene(s), gaussians(g), options(o), own_writer(std::move(own)), writer(w) {}
};

namespace {

void check_options(const SceneVideoOptions& o) {
  if (!(o.fps > 0) || !(o.fps <= 240)) throw Error("--fps must be within (0, 240]");
  if (o.duration < 0) throw Error("--duration must be 0 (the clip's own length) or more");
  const auto& s = o.stretch;
  if (s.frames > 0 && !(s.first_frame >= 0 && s.first_frame <= s.end_frame && s.end_frame <= s.frames))
    throw Error("a video's stretch must lie within its frames");
}

// The whole video's frame count over the timeline span T0..T1 (the scene's, unless a stretch says).
int video_frames(const SceneVideoOptions& o, double t0, double t1) {
  const double duration = o.duration > 0 ? o.duration : t1 - t0;
  if (!(duration > 0)) throw Error("--video: the scene has no timeline to play; give --duration SECONDS");
  return std::max(1, static_cast<int>(std::lround(duration * o.fps)));
}

}  // namespace

SceneVideo::SceneVideo(const Scene4D& scene, const splat::GaussianScene& gaussians, const SceneVideoOptions& o,
                       const std::filesystem::path& out) {
  check_options(o);
  const auto [t0, t1] = timeline_span(scene);
  video_frames(o, t0, t1);  // refuses a scene without a timeline before the file is made
  auto writer = std::make_unique<H264Writer>(out, o.width, o.height, o.fps);
  H264Writer& w = *writer;
  state_ = std::make_unique<State>(scene, gaussians, o, std::move(writer), w);
  start(scene, o);
}

SceneVideo::SceneVideo(const Scene4D& scene, const splat::GaussianScene& gaussians, const SceneVideoOptions& o,
                       H264Writer& writer) {
  check_options(o);
  state_ = std::make_unique<State>(scene, gaussians, o, nullptr, writer);
  start(scene, o);
}

void SceneVideo::start(const Scene4D& scene, const SceneVideoOptions& o) {
  State& v = *state_;
  const SceneVideoOptions::Stretch& stretch = o.stretch;
  if (stretch.frames > 0) {
    v.t0 = stretch.t0;
    v.t1 = stretch.t1;
    v.total = stretch.frames;
    v.first = stretch.first_frame;
    frames_ = stretch.end_frame - stretch.first_frame;
  } else {
    std::tie(v.t0, v.t1) = timeline_span(scene);
    v.total = frames_ = video_frames(o, v.t0, v.t1);
  }
  const double t_first = v.total > 1 ? v.t0 + (v.t1 - v.t0) * v.first / (v.total - 1) : v.t0;
  v.scale = measure_scene(scene);
  v.period = frame_period(scene);
  v.fixed = build_static_layers(
      scene, &v.gaussians, o.layers,
      depth_origin(scene, visible_at(scene, t_first, FramePreference::Observed, v.period), v.scale), v.scale);
  constexpr int kLodLevels = 4;
  SceneLayers base;
  if (o.lod_pixels > 0 && !v.fixed.splats.empty())
    v.lod = std::make_unique<ViewLod>(splat::lod_levels(v.fixed.splats, kLodLevels));
  else
    base.splats = std::move(v.fixed.splats);
  v.renderer.set_layers(base);
}

SceneVideo::~SceneVideo() = default;

double SceneVideo::render_next() {
  State& v = *state_;
  const SceneVideoOptions& o = v.options;
  // What the caller had bound goes back after the frame. The program above all: a program deleted
  // while current lives on until another is used, so when this video's renderer goes, a caller that
  // saved and restores the current program (ImGui's renderer does) would restore a dead one.
  GLint framebuffer = 0, program = 0, vertex_array = 0, viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &framebuffer);
  glGetIntegerv(GL_CURRENT_PROGRAM, &program);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertex_array);
  glGetIntegerv(GL_VIEWPORT, viewport);
  // The clip's span stretched over the video: first frame at t0, last at t1.
  const int frame = v.first + done_;
  const double u = v.total > 1 ? static_cast<double>(frame) / (v.total - 1) : 0.0;
  const double t = v.t0 + (v.t1 - v.t0) * u;
  const VisibleAt visible = visible_at(v.scene, t, FramePreference::Observed, v.period);
  TimeLayers moving = build_time_layers(v.scene, &v.gaussians, o.layers, visible, t, -1, v.scale);
  SceneLayers drawn;
  drawn.points = {v.fixed.points, std::move(moving.points)};
  drawn.lines = std::move(moving.lines);
  drawn.images = std::move(moving.images);
  drawn.sky = v.fixed.sky;
  v.renderer.set_layers_keeping_splats(drawn);
  const Camera camera = path_camera(o.path, v.scene, t, u, o.width, o.height);
  if (v.lod) {
    std::vector<splat::Gaussian> splats = v.lod->select(camera, o.lod_pixels);
    splats.insert(splats.end(), moving.splats.begin(), moving.splats.end());
    v.renderer.set_dynamic_splats(splats);
  } else {
    v.renderer.set_dynamic_splats(moving.splats);
  }
  v.drawn_splats += v.renderer.splat_count();
  cv::Mat image = v.renderer.render_image(camera);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(framebuffer));
  glUseProgram(static_cast<GLuint>(program));
  glBindVertexArray(static_cast<GLuint>(vertex_array));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  if (o.timeline) burn_timeline(image, t, v.t0, v.t1);
  v.writer.write(image);
  ++done_;
  return t;
}

SceneVideoResult SceneVideo::commit() {
  State& v = *state_;
  if (!v.own_writer) throw Error("a video drawn into its caller's writer is committed by its caller");
  v.writer.commit();
  return result();
}

SceneVideoResult SceneVideo::result() const {
  const State& v = *state_;
  SceneVideoResult r;
  r.frames = done_;
  r.splats_per_frame = done_ > 0 ? v.drawn_splats / static_cast<size_t>(done_) : 0;
  r.points = v.renderer.point_count();
  r.encoder = v.writer.encoder_name();
  return r;
}

SceneVideoResult render_scene_video(const Scene4D& scene, const splat::GaussianScene& gaussians,
                                    const SceneVideoOptions& o, const std::filesystem::path& out,
                                    const std::function<bool(int, int, double)>& on_frame) {
  SceneVideo video(scene, gaussians, o, out);
  while (!video.finished()) {
    const double t = video.render_next();
    if (on_frame && !on_frame(video.done(), video.frames(), t)) return {};  // nothing is left at OUT
  }
  return video.commit();
}

}  // namespace lfg::render
