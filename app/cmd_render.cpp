// `lfg4d render`: draws a fused scene at a time from a camera into a PNG, or over the clip's time along
// a camera path into an H.264 video, headlessly (OSMesa or EGL).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "app/commands.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "render/camera_spec.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "recon/scene_at_time.h"
#include "recon/train/progress.h"
#include "recon/video_writer.h"
#include "render/camera_path.h"
#include "render/view_lod.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "splat/gltf_splats.h"
#include "splat/lod_set.h"
#include "splat/ply_3dgs.h"
#include "splat/sog_file.h"
#include "splat/splat_file.h"
#include "splat/spz_file.h"

namespace lfg::app {
namespace {

struct RenderCommand {
  std::string scene, camera = "orbit:20,25,1.5x", size = "1280x720", out;
  double time = NAN;
  std::string draw = "auto", color = "rgb", splats, gl = "auto", overlays = "auto";
  float point_size = 2;
  bool predicted_cloud = false, all_frustums = false;
  std::string frames = "all";
  // --video: along --path over the clip's time (or --duration seconds of video) at --fps.
  std::string video, path = "follow";
  double fps = 30, duration = 0;
  float lod_pixels = 32;  // measured on the highway: 29 dB against every splat, a third of the time of 16 (36 dB)
  bool no_time = false;
  bool no_sky = false;
};

// The splats to draw: read from --splats, or made from the scene as the viewer makes them.
splat::GaussianScene load_splats(const RenderCommand& opt, const std::shared_ptr<const Scene4D>& scene) {
  if (opt.splats.empty()) {
    pipeline::Options options;
    options.last = pipeline::Stage::Splats;
    return pipeline::run(pipeline::Input::fused(scene, opt.scene), options).splats;
  }
  const std::filesystem::path path(opt.splats);
  splat::GaussianScene file;
  const std::string ext = path.extension().string();
  if (ext == ".splat") file.static_gaussians = splat::read_splat_file(path);
  else if (ext == ".ply") file.static_gaussians = splat::read_3dgs_ply(path).gaussians;
  else if (ext == ".spz") file.static_gaussians = splat::read_spz(path);
  else if (ext == ".sog" || path.filename() == "meta.json") file.static_gaussians = splat::read_sog(path);
  else if (ext == ".glb") file.static_gaussians = splat::read_gltf_splats(path);
  else throw file_error(opt.splats, "splats must be a 3DGS .ply, .splat, .spz, .sog (or its meta.json) or splats_static.glb");
  return file;
}

// The viewer's layer options and rules (render/scene_layers.h), so each picture is its 3D view.
// THROUGH_FRAME: the camera is a frame's own (or rides with the ego car, as a follow path does), where
// overlays would frame the image and points leave black gaps between them.
render::LayerOptions layer_options(const RenderCommand& opt, bool through_frame) {
  render::LayerOptions layers;
  layers.color = render::parse_point_coloring(opt.color);
  layers.point_size = opt.point_size;
  if (opt.overlays != "on" && opt.overlays != "off" && opt.overlays != "auto")
    throw Error("--overlays must be on, off or auto");
  const bool overlays = opt.overlays == "on" || (opt.overlays == "auto" && !through_frame);
  layers.cameras = layers.trajectory = layers.grid = layers.instances = overlays;
  if (opt.draw != "points" && opt.draw != "splats" && opt.draw != "auto")
    throw Error("--draw must be points, splats or auto");
  layers.as_splats = opt.draw == "splats" || (opt.draw == "auto" && through_frame);
  layers.predicted_cloud = opt.predicted_cloud;
  layers.all_frustums = opt.all_frustums;
  layers.frames = render::parse_frame_filter(opt.frames);
  layers.sky = !opt.no_sky;
  return layers;
}

void run_image(const RenderCommand& opt) {
  const Size size = parse_size(opt.size, "--image-size");
  const auto loaded = std::make_shared<const Scene4D>(fusion::load_scene(opt.scene));
  const Scene4D& scene = *loaded;
  const render::CameraChoice view =
      render::parse_camera_spec(opt.camera, scene, std::isnan(opt.time) ? 0.0 : opt.time, size.width, size.height);
  const double time = std::isnan(opt.time) ? view.time : opt.time;
  const render::LayerOptions layers = layer_options(opt, view.frame_camera >= 0);
  const splat::GaussianScene gaussians = layers.as_splats ? load_splats(opt, loaded) : splat::GaussianScene{};
  const VisibleAt visible = visible_at(scene, time, FramePreference::Observed, frame_period(scene));
  const render::SceneLayers drawn =
      render::scene_layers(scene, &gaussians, layers, visible, time, render::measure_scene(scene));

  auto context = render::create_offscreen_context(render::parse_context_kind(opt.gl));
  render::Renderer renderer;
  renderer.set_layers(drawn);
  const cv::Mat image = renderer.render_image(view.camera);
  render::write_png(opt.out, image);
  std::cout << "wrote " << opt.out << " (" << size.width << "x" << size.height << ", t = " << time << " s, "
            << renderer.point_count() << " points, " << renderer.splat_count() << " splats; "
            << render::context_kind_name(context->kind()) << ": " << context->info().renderer << ")\n";
}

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

void run_video(const RenderCommand& opt) {
  const auto started = std::chrono::steady_clock::now();
  if (!(opt.fps > 0) || !(opt.fps <= 240)) throw Error("--fps must be within (0, 240]");
  if (opt.duration < 0) throw Error("--duration must be 0 (the clip's own length) or more");
  const Size size = parse_size(opt.size, "--image-size");
  const auto loaded = std::make_shared<const Scene4D>(fusion::load_scene(opt.scene));
  const Scene4D& scene = *loaded;
  const auto [t0, t1] = render::timeline_span(scene);
  const double duration = opt.duration > 0 ? opt.duration : t1 - t0;
  if (!(duration > 0)) throw Error("--video: the scene has no timeline to play; give --duration SECONDS");
  const int frames = std::max(1, static_cast<int>(std::lround(duration * opt.fps)));
  const render::CameraPath path = render::parse_camera_path(opt.path, scene);
  const render::LayerOptions layers = layer_options(opt, path.kind == render::CameraPath::Kind::Follow);
  const splat::GaussianScene gaussians = layers.as_splats ? load_splats(opt, loaded) : splat::GaussianScene{};
  const render::SceneScale scale = render::measure_scene(scene);
  const double period = frame_period(scene);

  auto context = render::create_offscreen_context(render::parse_context_kind(opt.gl));
  render::Renderer renderer;
  // The static half built once, the moving half at each frame's time: the viewer's split. With
  // --lod-pixels the static splats are chosen per frame by distance (render/view_lod.h), else they
  // stay on the GPU from the start.
  render::StaticLayers fixed = render::build_static_layers(
      scene, &gaussians, layers, render::depth_origin(scene, visible_at(scene, t0, FramePreference::Observed, period), scale),
      scale);
  constexpr int kLodLevels = 4;
  const bool lod = opt.lod_pixels > 0 && !fixed.splats.empty();
  const render::ViewLod view_lod(lod ? splat::lod_levels(fixed.splats, kLodLevels) : std::vector<splat::LodLevel>{});
  render::SceneLayers base;
  if (!lod) base.splats = std::move(fixed.splats);
  renderer.set_layers(base);
  size_t drawn_splats = 0;
  H264Writer writer(opt.video, size.width, size.height, opt.fps);
  train::ProgressBar bar(frames, 0, true);
  for (int i = 0; i < frames; ++i) {
    // The clip's span stretched over the video: first frame at t0, last at t1.
    const double u = frames > 1 ? static_cast<double>(i) / (frames - 1) : 0.0;
    const double t = t0 + (t1 - t0) * u;
    const VisibleAt visible = visible_at(scene, t, FramePreference::Observed, period);
    render::TimeLayers moving = render::build_time_layers(scene, &gaussians, layers, visible, t, -1, scale);
    render::SceneLayers drawn;
    drawn.points = {fixed.points, std::move(moving.points)};
    drawn.lines = std::move(moving.lines);
    drawn.images = std::move(moving.images);
    drawn.sky = fixed.sky;
    renderer.set_layers_keeping_splats(drawn);
    const render::Camera camera = render::path_camera(path, scene, t, u, size.width, size.height);
    if (lod) {
      std::vector<splat::Gaussian> splats = view_lod.select(camera, opt.lod_pixels);
      splats.insert(splats.end(), moving.splats.begin(), moving.splats.end());
      renderer.set_dynamic_splats(splats);
    } else {
      renderer.set_dynamic_splats(moving.splats);
    }
    drawn_splats += renderer.splat_count();
    cv::Mat image = renderer.render_image(camera);
    if (!opt.no_time) burn_timeline(image, t, t0, t1);
    writer.write(image);
    char status[48];
    std::snprintf(status, sizeof status, "frames  t = %.2f s", t);
    bar.update(i + 1, status);
  }
  bar.finish();
  writer.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("wrote %s (%d frames at %g fps, %dx%d, t = %.2f..%.2f s, %zu splats a frame on average, %zu points; %s; "
              "H.264 by %s) in %.1f s\n",
              opt.video.c_str(), frames, opt.fps, size.width, size.height, t0, t1, drawn_splats / frames,
              renderer.point_count(), context->info().renderer.c_str(), writer.encoder_name(), seconds);
}

void run(const RenderCommand& opt) {
  if (opt.video.empty() == opt.out.empty()) throw Error("render: give --out FILE.png or --video FILE.mp4 (one of them)");
  if (opt.video.empty()) run_image(opt);
  else run_video(opt);
}

}  // namespace

void add_render(CLI::App& root) {
  auto* cmd = root.add_subcommand("render", "Render a fused scene headlessly from a camera to a PNG");
  auto opt = std::make_shared<RenderCommand>();
  cmd->add_option("--scene", opt->scene, "Scene folder (from fuse or run)")->required();
  cmd->add_option("--time", opt->time, "Time in seconds (default: the frame's time for frame:K, else 0)");
  cmd->add_option("--camera", opt->camera, "frame:K | orbit:AZ,EL,DIST (DIST: scene units, or Kx of the scene's size) | FILE.json")->capture_default_str();
  cmd->add_option("--image-size", opt->size, "Image size WxH")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output PNG");
  cmd->add_option("--video", opt->video, "Output H.264 MP4 along --path over the clip's time (instead of --out)");
  cmd->add_option("--path", opt->path,
                  "Video camera path: follow[:BEHIND,ABOVE,AHEAD] | orbit[:EL,DIST,TURNS] | FILE.json (keyframes); "
                  "distances in scene units or Kx of the scene's size")
      ->capture_default_str();
  cmd->add_option("--fps", opt->fps, "Video frame rate")->capture_default_str();
  cmd->add_option("--duration", opt->duration,
                  "Video length in seconds, the clip's span stretched or squeezed to it (default: the clip's own length)");
  cmd->add_option("--lod-pixels", opt->lod_pixels,
                  "Video splats: far from the camera, merged ones whose voxel spans at most this many pixels "
                  "(render/view_lod.h; 0 draws every splat everywhere)")
      ->capture_default_str();
  cmd->add_flag("--no-time", opt->no_time, "Leave the timeline (t = ... s and its bar) out of the video");
  cmd->add_option("--draw", opt->draw,
                  "points | splats (the static cloud and moving things as Gaussian splats) | auto (splats through a "
                  "frame's camera, where points leave gaps; points elsewhere)")
      ->capture_default_str();
  cmd->add_flag("--predicted-cloud", opt->predicted_cloud, "Also draw the static points fused from predicted frames");
  cmd->add_option("--frames", opt->frames, "Content of which frames: all | observed | predicted")->capture_default_str();
  cmd->add_flag("--no-sky", opt->no_sky,
                "Leave the scene's sky map out (the sky the frames saw, drawn behind the scene at infinity)");
  cmd->add_flag("--all-frustums", opt->all_frustums,
                "Every frame's frustum (default: those within 5 frames of --time, as the viewer draws them)");
  cmd->add_option("--color", opt->color, "Point colouring: rgb | semantic | depth | confidence | motion | observed-predicted")
      ->capture_default_str();
  cmd->add_option("--splats", opt->splats, "Splats to draw (.ply or .splat; default: initialised from the scene)");
  cmd->add_option("--point-size", opt->point_size, "Point size in pixels")->capture_default_str();
  cmd->add_option("--overlays", opt->overlays, "Frustums, trajectory, grid, boxes: on | off | auto (off for frame:K)")
      ->capture_default_str();
  cmd->add_option("--gl", opt->gl, "GL context: auto (LFG_GL, else EGL then OSMesa) | egl | osmesa")->capture_default_str();
  cmd->footer(
      "orbit:AZ,EL,DIST circles the ego camera at --time: azimuth 0 looks along the first camera's forward axis,\n"
      "elevation is above the horizon; DIST is in scene units, or Kx for K times the scene's size (its robust\n"
      "radius; the default 1.5x frames a scene whatever the model's scale). A camera JSON holds cam_to_world\n"
      "(4x4, OpenCV axes) with fx, fy, cx, cy, width, height, or an \"orbit\" object (target, azimuth_deg,\n"
      "elevation_deg, distance, fov_y_deg).");
  cmd->callback([opt] { run(*opt); });
}

}  // namespace lfg::app
