// `lfg4d render`: draws a fused scene at a time from a camera into a PNG, headlessly (OSMesa or EGL).
#include <cmath>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "render/camera_spec.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "recon/scene_at_time.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "splat/ply_3dgs.h"
#include "splat/splat_file.h"

namespace lfg::app {
namespace {

struct RenderCommand {
  std::string scene, camera = "orbit:20,25,1.5x", size = "1280x720", out;
  double time = NAN;
  std::string draw = "auto", color = "rgb", splats, gl = "auto", overlays = "auto";
  float point_size = 2;
  bool predicted_cloud = false, all_frustums = false;
  std::string frames = "all";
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
  if (path.extension() == ".splat") file.static_gaussians = splat::read_splat_file(path);
  else if (path.extension() == ".ply") file.static_gaussians = splat::read_3dgs_ply(path).gaussians;
  else throw file_error(opt.splats, "splats must be a 3DGS .ply or a .splat file");
  return file;
}

void run(const RenderCommand& opt) {
  const Size size = parse_size(opt.size, "--image-size");
  const auto loaded = std::make_shared<const Scene4D>(fusion::load_scene(opt.scene));
  const Scene4D& scene = *loaded;
  const render::CameraChoice view =
      render::parse_camera_spec(opt.camera, scene, std::isnan(opt.time) ? 0.0 : opt.time, size.width, size.height);
  const double time = std::isnan(opt.time) ? view.time : opt.time;

  // The viewer's layer options and rules (render/scene_layers.h), so this image is its 3D view.
  render::LayerOptions layers;
  layers.color = render::parse_point_coloring(opt.color);
  layers.point_size = opt.point_size;
  // Through a frame's own camera the overlays would frame the image; elsewhere they explain the scene.
  if (opt.overlays != "on" && opt.overlays != "off" && opt.overlays != "auto")
    throw Error("--overlays must be on, off or auto");
  const bool overlays = opt.overlays == "on" || (opt.overlays == "auto" && view.frame_camera < 0);
  layers.cameras = layers.trajectory = layers.grid = layers.instances = overlays;
  if (opt.draw != "points" && opt.draw != "splats" && opt.draw != "auto")
    throw Error("--draw must be points, splats or auto");
  // Through a frame's camera points leave black gaps between them; splats cover the image.
  layers.as_splats = opt.draw == "splats" || (opt.draw == "auto" && view.frame_camera >= 0);
  layers.predicted_cloud = opt.predicted_cloud;
  layers.all_frustums = opt.all_frustums;
  layers.frames = render::parse_frame_filter(opt.frames);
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

}  // namespace

void add_render(CLI::App& root) {
  auto* cmd = root.add_subcommand("render", "Render a fused scene headlessly from a camera to a PNG");
  auto opt = std::make_shared<RenderCommand>();
  cmd->add_option("--scene", opt->scene, "Scene folder (from fuse or run)")->required();
  cmd->add_option("--time", opt->time, "Time in seconds (default: the frame's time for frame:K, else 0)");
  cmd->add_option("--camera", opt->camera, "frame:K | orbit:AZ,EL,DIST (DIST: scene units, or Kx of the scene's size) | FILE.json")->capture_default_str();
  cmd->add_option("--image-size", opt->size, "Image size WxH")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output PNG")->required();
  cmd->add_option("--draw", opt->draw,
                  "points | splats (the static cloud and moving things as Gaussian splats) | auto (splats through a "
                  "frame's camera, where points leave gaps; points elsewhere)")
      ->capture_default_str();
  cmd->add_flag("--predicted-cloud", opt->predicted_cloud, "Also draw the static points fused from predicted frames");
  cmd->add_option("--frames", opt->frames, "Content of which frames: all | observed | predicted")->capture_default_str();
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
