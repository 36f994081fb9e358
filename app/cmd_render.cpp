// `lfg4d render`: draws a fused scene at a time from a camera into a PNG, or over the clip's time along
// a camera path into an H.264 video, headlessly (OSMesa or EGL).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "pipeline/clip_parts.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "render/camera_spec.h"
#include "render/gl_context.h"
#include "recon/png_file.h"
#include "render/renderer.h"
#include "render/scene_video.h"
#include "recon/scene_at_time.h"
#include "recon/train/progress.h"
#include "render/camera_path.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "splat/gltf_splats.h"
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

// The scene folder drawn at TIME: --scene itself, or for a long clip's parts folder (pipeline/clip_parts.h)
// the part holding TIME.
std::filesystem::path scene_folder_at(const RenderCommand& opt, double time) {
  if (!pipeline::is_parts_folder(opt.scene)) return opt.scene;
  const pipeline::PartsIndex index = pipeline::load_parts_index(opt.scene);
  return std::filesystem::path(opt.scene) / index.parts[index.part_at(time)].dir;
}

// The viewer's layer options and rules (render/scene_layers.h), so each picture is its 3D view.
// THROUGH_FRAME: the camera is a frame's own (or rides with the ego car, as a follow path does), where
// overlays would frame the image and points leave black gaps between them.
render::LayerOptions layer_options(const RenderCommand& opt, bool through_frame) {
  render::LayerOptions layers = render::automatic_layers(through_frame);
  layers.color = render::parse_point_coloring(opt.color);
  layers.point_size = opt.point_size;
  if (opt.overlays != "on" && opt.overlays != "off" && opt.overlays != "auto")
    throw Error("--overlays must be on, off or auto");
  if (opt.overlays != "auto") layers.cameras = layers.trajectory = layers.grid = layers.instances = opt.overlays == "on";
  if (opt.draw != "points" && opt.draw != "splats" && opt.draw != "auto")
    throw Error("--draw must be points, splats or auto");
  if (opt.draw != "auto") layers.as_splats = opt.draw == "splats";
  layers.predicted_cloud = opt.predicted_cloud;
  layers.all_frustums = opt.all_frustums;
  layers.frames = render::parse_frame_filter(opt.frames);
  layers.sky = !opt.no_sky;
  return layers;
}

void run_image(const RenderCommand& opt) {
  const Size size = parse_size(opt.size, "--image-size");
  const auto loaded =
      std::make_shared<const Scene4D>(fusion::load_scene(scene_folder_at(opt, std::isnan(opt.time) ? 0.0 : opt.time)));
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
  write_png(opt.out, image);
  std::cout << "wrote " << opt.out << " (" << size.width << "x" << size.height << ", t = " << time << " s, "
            << renderer.point_count() << " points, " << renderer.splat_count() << " splats; "
            << render::context_kind_name(context->kind()) << ": " << context->info().renderer << ")\n";
}

// The video's options from the flags; the camera path's distances measured on SCENE.
render::SceneVideoOptions video_options(const RenderCommand& opt, const Size& size, const Scene4D& scene) {
  render::SceneVideoOptions video;
  video.width = size.width;
  video.height = size.height;
  video.fps = opt.fps;
  video.duration = opt.duration;
  video.path = render::parse_camera_path(opt.path, scene);
  video.layers = layer_options(opt, video.path.kind == render::CameraPath::Kind::Follow);
  video.lod_pixels = opt.lod_pixels;
  video.timeline = !opt.no_time;
  return video;
}

// One scene's video, or a long clip's parts one after the other into one file: each part draws the
// frames in its own time (pipeline::PartsIndex::part_at), loaded when its first frame comes and released
// after its last, so memory holds one part. The path's distances are measured on the first part.
void run_video(const RenderCommand& opt) {
  const auto started = std::chrono::steady_clock::now();
  const Size size = parse_size(opt.size, "--image-size");
  const bool in_parts = pipeline::is_parts_folder(opt.scene);
  pipeline::PartsIndex index;
  if (in_parts) index = pipeline::load_parts_index(opt.scene);
  auto folder = [&](size_t k) { return in_parts ? std::filesystem::path(opt.scene) / index.parts[k].dir : std::filesystem::path(opt.scene); };
  auto scene = std::make_shared<const Scene4D>(fusion::load_scene(folder(0)));
  render::SceneVideoOptions video = video_options(opt, size, *scene);
  auto [t0, t1] = render::timeline_span(*scene);
  int total = 0;
  if (in_parts) {
    t0 = index.parts.front().start();
    t1 = index.parts.back().times.back();
    const double duration = opt.duration > 0 ? opt.duration : t1 - t0;
    if (!(duration > 0)) throw file_error(opt.scene, "its parts have no timeline to play; give --duration SECONDS");
    total = std::max(1, static_cast<int>(std::lround(duration * opt.fps)));
  }
  auto context = render::create_offscreen_context(render::parse_context_kind(opt.gl));
  std::unique_ptr<train::ProgressBar> bar;
  auto progress = [&](int done, int frames, double t) {
    if (!bar) bar = std::make_unique<train::ProgressBar>(frames, 0, true);
    char status[48];
    std::snprintf(status, sizeof status, "frames  t = %.2f s", t);
    bar->update(done, status);
  };
  render::SceneVideoResult r;
  if (!in_parts) {
    const splat::GaussianScene gaussians = video.layers.as_splats ? load_splats(opt, scene) : splat::GaussianScene{};
    r = render::render_scene_video(*scene, gaussians, video, opt.video, [&](int done, int frames, double t) {
      progress(done, frames, t);
      return true;
    });
  } else {
    H264Writer writer(opt.video, size.width, size.height, opt.fps);
    size_t splats = 0;
    int first = 0;
    for (size_t k = 0; k < index.parts.size(); ++k) {
      // This part's frames: up to the first frame at or after the next part's start.
      int end = total;
      if (k + 1 < index.parts.size())
        for (int i = first; i < total; ++i)
          if (t0 + (t1 - t0) * (total > 1 ? static_cast<double>(i) / (total - 1) : 0.0) >=
              index.parts[k + 1].start() - kTimeEpsilon) {
            end = i;
            break;
          }
      if (end == first) continue;
      if (k > 0) scene = std::make_shared<const Scene4D>(fusion::load_scene(folder(k)));
      const splat::GaussianScene gaussians = video.layers.as_splats ? load_splats(opt, scene) : splat::GaussianScene{};
      video.stretch = {t0, t1, total, first, end};
      render::SceneVideo part(*scene, gaussians, video, writer);
      while (!part.finished()) progress(first + part.done() + 1, total, part.render_next());
      const render::SceneVideoResult done = part.result();
      splats += done.splats_per_frame * static_cast<size_t>(done.frames);
      r.frames += done.frames;
      r.points = done.points;
      first = end;
    }
    writer.commit();
    r.splats_per_frame = r.frames > 0 ? splats / static_cast<size_t>(r.frames) : 0;
    r.encoder = writer.encoder_name();
  }
  if (bar) bar->finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("wrote %s (%d frames at %g fps, %dx%d, t = %.2f..%.2f s%s, %zu splats a frame on average, %zu points; "
              "%s; H.264 by %s) in %.1f s\n",
              opt.video.c_str(), r.frames, opt.fps, size.width, size.height, t0, t1,
              in_parts ? (", " + std::to_string(index.parts.size()) + " parts").c_str() : "", r.splats_per_frame,
              r.points, context->info().renderer.c_str(), r.encoder, seconds);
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
