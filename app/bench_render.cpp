// `lfg4d bench render`: the renderer on an offscreen context (OSMesa llvmpipe by default), each figure
// with a baseline measured in the same run:
//  - sorting 1 M splat depths (keys + 16-bit counting sort, one thread) against std::sort of
//    (depth, index) pairs;
//  - frames of 1 M splats at 1280x720 with a new view each frame (so every frame re-sorts), split into
//    sort and draw, against an empty frame (clear + finish);
//  - frames per second for 100 k splats, 1 M splats and 1 M points, with the CPU time of all threads per
//    frame (steadier than wall time on a shared machine: llvmpipe renders on the CPU).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>

#include "app/bench.h"
#include "app/commands.h"
#include "app/number_checks.h"
#include "render/framebuffer.h"
#include "render/gl_api.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "render/splat_sort.h"

namespace lfg::app {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchRenderOptions {
  int frames = 5;
  std::string size = "1280x720", gl = "osmesa";
};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// N splats scattered over a 80 m x 60 m street-sized slab, 3 to 12 cm across, in random order.
std::vector<splat::Gaussian> street_splats(size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<splat::Gaussian> out(n);
  for (auto& g : out) {
    g.position = {80 * u(rng) - 40, 6 * u(rng) - 4.5f, 60 * u(rng)};
    g.scale = Eigen::Vector3f(0.03f + 0.09f * u(rng), 0.03f + 0.09f * u(rng), 0.01f + 0.02f * u(rng));
    g.rotation = Eigen::Quaternionf(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f).normalized();
    g.color = {u(rng), u(rng), u(rng)};
    g.opacity = 0.3f + 0.7f * u(rng);
  }
  return out;
}

render::Camera bench_camera(int frame, int width, int height) {
  render::OrbitView v;
  v.target = {0, 0, 30};
  v.azimuth_deg = 10.0f * frame;  // a new direction every frame: every frame re-sorts
  v.elevation_deg = 25;
  v.distance = 45;
  return render::orbit_camera(v, width, height);
}

struct FrameTimes {
  double total = 0, sort = 0;
  double cpu = 0;  // CPU time of the whole process (llvmpipe's threads and the sorter's included)
};

// Mean over FRAMES of draw-to-finish time with a new view each frame (the first frame, which compiles
// and uploads, is not counted).
FrameTimes time_frames(render::Renderer& renderer, render::Framebuffer& fb, int frames) {
  FrameTimes t;
  for (int f = -1; f < frames; ++f) {
    const render::Camera cam = bench_camera(f + 1, fb.width(), fb.height());
    fb.bind();
    const auto t0 = Clock::now();
    const std::clock_t cpu0 = std::clock();
    renderer.draw(cam, {0, 0, fb.width(), fb.height()});
    glFinish();
    if (f < 0) continue;
    t.total += ms_since(t0) / frames;
    t.cpu += 1000.0 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC / frames;
    t.sort += renderer.last_sort_ms() / frames;
  }
  return t;
}

void run(const BenchRenderOptions& opt) {
  const Size size = parse_size(opt.size, "--image-size");
  auto context = render::create_offscreen_context(render::parse_context_kind(opt.gl));
  const render::ContextInfo info = context->info();
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("bench render: %s, %s (%s), LP_NUM_THREADS=%s, %dx%d, mean of %d frames\n",
              render::context_kind_name(context->kind()), info.renderer.c_str(), info.version.c_str(),
              threads && *threads ? threads : "(default: all cores)", size.width, size.height, opt.frames);

  // Sorting 1 M keys on this thread.
  const auto splats_1m = street_splats(1000000);
  std::vector<Eigen::Vector3f> positions(splats_1m.size());
  for (size_t i = 0; i < positions.size(); ++i) positions[i] = splats_1m[i].position;
  const Eigen::Vector4f row = render::depth_row(bench_camera(1, size.width, size.height).world_to_camera());
  std::vector<uint32_t> order;
  render::SortScratch scratch;
  render::sort_far_to_near(positions, row, order, scratch);  // warm the scratch buffers
  double counting = 1e300, baseline = 1e300;
  for (int r = 0; r < 5; ++r) {
    auto t0 = Clock::now();
    render::sort_far_to_near(positions, row, order, scratch);
    counting = std::min(counting, ms_since(t0));
    std::vector<std::pair<float, uint32_t>> pairs(positions.size());
    t0 = Clock::now();
    for (size_t i = 0; i < positions.size(); ++i)
      pairs[i] = {row.head<3>().dot(positions[i]) + row.w(), static_cast<uint32_t>(i)};
    std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    baseline = std::min(baseline, ms_since(t0));
  }
  std::printf("  sort 1 M splats (keys + 16-bit counting sort, 1 thread): %7.2f ms  (%.1fx faster than std::sort of "
              "(depth, index) pairs: %.1f ms)\n",
              counting, baseline / counting, baseline);

  render::Framebuffer fb(size.width, size.height);
  render::Renderer renderer;
  render::SceneLayers empty;
  renderer.set_layers(empty);
  const FrameTimes base = time_frames(renderer, fb, opt.frames);
  std::printf("  empty frame (clear + finish, the baseline):            %7.2f ms\n", base.total);

  auto report = [&](const char* what, const FrameTimes& t) {
    std::printf("  %-22s %8.1f ms/frame = sort %6.1f + draw %7.1f   %6.2f fps  (%.0fx the empty frame)  CPU %7.1f "
                "ms/frame\n",
                what, t.total, t.sort, t.total - t.sort, 1000 / t.total, t.total / base.total, t.cpu);
  };
  render::SceneLayers layers;
  layers.splats.assign(splats_1m.begin(), splats_1m.begin() + 100000);
  renderer.set_layers(layers);
  report("100 k splats", time_frames(renderer, fb, opt.frames));
  layers.splats = splats_1m;
  renderer.set_layers(layers);
  report("1 M splats", time_frames(renderer, fb, opt.frames));
  render::SceneLayers points;
  render::PointLayer cloud;
  cloud.positions = positions;
  for (const auto& g : splats_1m)
    cloud.colors.push_back({static_cast<uint8_t>(255 * g.color.x()), static_cast<uint8_t>(255 * g.color.y()),
                            static_cast<uint8_t>(255 * g.color.z())});
  points.points.push_back(std::move(cloud));
  renderer.set_layers(points);
  report("1 M points (2 px)", time_frames(renderer, fb, opt.frames));
  std::printf("  (a frame here re-sorts synchronously; the viewer sorts on a worker and draws with the last order,\n"
              "   so its frame time is the draw time while the view turns)\n");
}

}  // namespace

void add_bench_render(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("render", "Benchmark the renderer: splat sort, 1 M splats at 1280x720, points");
  auto opt = std::make_shared<BenchRenderOptions>();
  cmd->add_option("--frames", opt->frames, "Frames per measurement")->capture_default_str()->check(positive_number());
  cmd->add_option("--image-size", opt->size, "Framebuffer (image) size WxH")->capture_default_str();
  cmd->add_option("--gl", opt->gl, "GL context: osmesa | egl | auto")->capture_default_str();
  cmd->callback([opt] { run(*opt); });
}

}  // namespace lfg::app
