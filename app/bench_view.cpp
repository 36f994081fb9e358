// `lfg4d bench view`: frames per second of the whole viewer (UI + 3D view) offscreen, on a synthetic
// street of 1 M static points with moving splatted cars, playing (so the moving splats change every
// frame), against the bare UI with no scene measured in the same run. On llvmpipe this measures the
// CPU rasteriser; the goal on a real GPU is 60 fps at this size.
#include <cstdio>
#include <memory>
#include <random>

#include "app/bench.h"
#include "app/commands.h"
#include "ui/viewer_app.h"

namespace lfg::app {
namespace {

struct BenchViewOptions {
  int points = 1000000, cars = 8, splats_per_car = 5000, frames = 20;
  std::string size = "1280x720", gl = "osmesa";
};

// A straight street: road and facades of points, 40 frames of cameras at 10 Hz driving along +z, cars
// of splats moving along it.
std::shared_ptr<ui::LoadedScene> bench_scene(const BenchViewOptions& o, bool static_splats) {
  auto out = std::make_shared<ui::LoadedScene>();
  Scene4D& scene = out->scene;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  scene.static_cloud.reserve(o.points);
  for (int i = 0; i < o.points; ++i) {
    const float z = u(rng) * 80, side = u(rng);
    Eigen::Vector3f p;
    uint8_t label;
    if (side < 0.5f) {
      p = {u(rng) * 14 - 7, 1.5f, z};  // road (y points down; the camera is 1.5 above it)
      label = 0;
    } else {
      p = {side < 0.75f ? -7.0f : 7.0f, 1.5f - u(rng) * 8, z};  // facades
      label = 6;
    }
    const uint8_t grey = static_cast<uint8_t>(90 + 120 * u(rng));
    scene.static_cloud.push_back(p, {grey, grey, static_cast<uint8_t>(grey * 0.9f)}, label, 0.5f + 0.5f * u(rng));
  }
  for (int f = 0; f < 40; ++f) {
    SceneCamera cam;
    cam.frame_index = f;
    cam.time = f * 0.1;
    cam.window = f / 5;
    cam.is_future = f >= 35;
    cam.predicted_from = cam.is_future ? 34 : -1;
    cam.cam_to_world(2, 3) = f * 1.5f;
    cam.intrinsics = {300, 300, 259, 147};
    cam.width = 518;
    cam.height = 294;
    scene.cameras.push_back(cam);
  }
  for (int c = 0; c < o.cars; ++c) {
    splat::DynamicObject car;
    car.instance = c;
    car.label = 1;
    for (int k = 0; k < o.splats_per_car; ++k) {
      splat::Gaussian g;
      g.position = {u(rng) * 1.8f - 0.9f, -u(rng) * 1.4f, u(rng) * 4.2f - 2.1f};
      g.scale = Eigen::Vector3f::Constant(0.06f);
      g.color = {0.7f, 0.1f + 0.1f * c, 0.1f};
      g.opacity = 0.8f;
      g.label = 1;
      car.gaussians.push_back(g);
    }
    for (int f = 0; f < 40; ++f) {
      Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
      pose.topRightCorner<3, 1>() = Eigen::Vector3f(c % 2 ? 2.5f : -2.5f, 1.5f, 5.0f + c * 9 + f * (c % 2 ? 1.0f : 2.0f));
      car.times.push_back(f * 0.1);
      car.object_to_world.push_back(pose);
      car.is_future.push_back(f >= 35);
    }
    out->splats.objects.push_back(std::move(car));
  }
  if (static_splats) {
    out->splats.static_gaussians.reserve(o.points);
    for (size_t i = 0; i < scene.static_cloud.size(); ++i) {
      splat::Gaussian g;
      g.position = scene.static_cloud.position[i];
      g.scale = Eigen::Vector3f::Constant(0.05f);
      const auto& c = scene.static_cloud.color[i];
      g.color = Eigen::Vector3f(c[0], c[1], c[2]) / 255.0f;
      g.label = scene.static_cloud.label[i];
      g.confidence = scene.static_cloud.confidence[i];
      g.opacity = 0.9f;
      out->splats.static_gaussians.push_back(g);
    }
  }
  scene.has_semantics = true;
  out->source = "bench street";
  return out;
}

ui::ViewerRunReport measure(const BenchViewOptions& o, std::shared_ptr<ui::LoadedScene> scene, bool splats,
                            const std::string& screenshot) {
  ui::ViewerRun run;
  const Size size = parse_size(o.size, "--window-size");
  run.width = size.width;
  run.height = size.height;
  run.context = render::parse_context_kind(o.gl);
  run.screenshot = screenshot;
  run.frames = o.frames;
  run.scene = std::move(scene);
  run.wait_for_work = false;  // as interactive use: draw with the last finished sort
  run.setup = [splats](ui::ViewerState& state) {
    state.layers.as_splats = splats;
    state.timeline.clock().play();
  };
  return ui::run_viewer(run);
}

void run_bench(const BenchViewOptions& o) {
  const std::string shot_dir = std::filesystem::temp_directory_path().string();
  std::printf("bench view: %s, %d frames each, static points %d, %d cars x %d splats, playing\n", o.size.c_str(),
              o.frames, o.points, o.cars, o.splats_per_car);
  const auto base = measure(o, nullptr, false, shot_dir + "/lfg4d-bench-view-empty.png");
  std::printf("  baseline (UI, no scene)            %7.1f fps  %7.1f ms/frame CPU  on %s\n", base.fps(),
              1000 * base.cpu_seconds / std::max(base.frames, 1), base.context.c_str());
  auto report = [&](const char* what, const ui::ViewerRunReport& r) {
    std::printf("  %-34s %7.1f fps  %7.1f ms/frame wall  %7.1f ms/frame CPU  %.2fx the baseline's frame time  (%zu points, "
                "%zu splats)\n",
                what, r.fps(), 1000 / std::max(r.fps(), 1e-9), 1000 * r.cpu_seconds / std::max(r.frames, 1),
                base.fps() / std::max(r.fps(), 1e-9), r.points, r.splats);
  };
  report("1M static points + moving splats", measure(o, bench_scene(o, false), true, shot_dir + "/lfg4d-bench-view-points.png"));
  report("1M static splats + moving splats", measure(o, bench_scene(o, true), true, shot_dir + "/lfg4d-bench-view-splats.png"));
  std::printf("  goal on a real GPU: 60 fps at this size (not measurable on llvmpipe)\n");
}

}  // namespace

void add_bench_view(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("view", "Viewer frames per second offscreen: 1M points / splats with moving splats");
  auto o = std::make_shared<BenchViewOptions>();
  cmd->add_option("--points", o->points, "Static points")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames per measurement")->capture_default_str();
  cmd->add_option("--window-size", o->size, "Viewer window size WxH")->capture_default_str();
  cmd->add_option("--gl", o->gl, "Offscreen context: osmesa or egl")->capture_default_str();
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace lfg::app
