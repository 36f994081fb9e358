// `lfg4d bench fuse`: the fusion hot paths on one window of 6 frames at 294x518 (~0.9 M points)
// of the synthetic street, single-threaded, each with a baseline measured in the same run:
//  - filtering (filter_frame; align_frame = filter + move into the world frame) against a plain pass
//    that reads every point once;
//  - voxel fusion (fusion::VoxelGrid) against the same accumulation in a std::unordered_map;
//  - the robust Sim(3) fit of two windows sharing 3 frames, and the whole fuse_prediction;
//  - splats: nearest-neighbour initialisation of 1 M points, 3DGS PLY export of 1 M Gaussians against a
//    plain write of the same bytes.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <thread>
#include <unordered_map>

#include "app/bench.h"
#include "app/commands.h"
#include "pipeline/pipeline.h"
#include "app/number_checks.h"
#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/voxel_grid.h"
#include "recon/fusion/window_chain.h"
#include "recon/synth/world.h"
#include "recon/atomic_file.h"
#include "splat/init_from_scene.h"
#include "splat/ply_3dgs.h"

namespace lfg::app {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchFuseOptions {
  int repeats = 5;
  uint64_t seed = 1;
  std::string pred;  // set: a whole clip's fusion instead (app/bench_fuse_clip.cpp)
};

// Best of `repeats` wall times of fn().
template <class F>
double best_seconds(int repeats, F&& fn) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

// Best of `repeats` CPU times of fn() on this thread: the figure a shared, busy machine does not inflate
// (fusion runs on one core).
template <class F>
double best_cpu_seconds(int repeats, F&& fn) {
  auto now = [] {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now();
    fn();
    best = std::min(best, now() - t0);
  }
  return best;
}

void report(const char* what, double points, double seconds, double baseline_seconds, const char* baseline) {
  std::printf("  %-34s %8.2f ms  %7.1f M points/s  (%.2fx the %s)\n", what, seconds * 1e3, points / seconds / 1e6,
              baseline_seconds / seconds, baseline);
}

// ---- Splat figures (splat/): nearest-neighbour initialisation of 1 M points and the 3DGS PLY export of
// 1 M Gaussians against a plain write of the same bytes to the same folder ----
namespace splat_figures {

// 1 M points on the surfaces of a street canyon (road and two facades) 2 cm apart with 5 mm noise, in
// random order as a hash voxel grid returns them.
PointCloud street_surface_points(size_t n) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0, 0.005f);
  const size_t side = static_cast<size_t>(std::sqrt(static_cast<double>(n) / 3)) + 1;
  std::vector<Eigen::Vector3f> points;
  points.reserve(n);
  for (size_t i = 0; points.size() < n; ++i) {
    const float u = 0.02f * static_cast<float>(i % side), v = 0.02f * static_cast<float>((i / side) % side);
    const size_t surface = i / (side * side);
    points.push_back(surface == 0   ? Eigen::Vector3f(u - 5, 1.5f + noise(rng), v)    // road
                     : surface == 1 ? Eigen::Vector3f(-5 + noise(rng), 1.5f - u, v)  // left facade
                                    : Eigen::Vector3f(5 + noise(rng), 1.5f - u, v));  // right facade
  }
  std::shuffle(points.begin(), points.end(), rng);
  PointCloud cloud;
  cloud.reserve(n);
  for (const auto& p : points) cloud.push_back(p, {128, 128, 128}, 0, 0.8f);
  return cloud;
}

// Flushes a finished file's pages to the disk, so both writes are timed to the disk, not the page cache.
void sync_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Best wall and best process CPU time over runs; CPU time is the figure a busy machine does not inflate.
struct Timing {
  double wall = 1e300, cpu = 1e300;
  template <class F>
  void run(F&& fn) {
    const std::clock_t cpu_start = std::clock();
    wall = std::min(wall, best_seconds(1, fn));
    cpu = std::min(cpu, static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
  }
};

void run(int repeats) {
  constexpr size_t kPoints = 1000000;
  const PointCloud cloud = street_surface_points(kPoints);
  repeats = std::clamp(repeats, 3, 5);  // seconds per run: a few runs are enough
  std::printf("splats: %zu surface points 2 cm apart in hash order, best of %d\n", kPoints, repeats);
  std::vector<splat::Gaussian> gaussians;
  for (int threads : {1, 0}) {
    splat::InitOptions options;
    options.threads = threads;
    Timing init;
    for (int r = 0; r < repeats; ++r) init.run([&] { gaussians = splat::gaussians_from_points(cloud, 0.02f, options); });
    const unsigned cores = threads == 1 ? 1 : std::max(1u, std::thread::hardware_concurrency());
    std::printf("  %-34s %8.3f s wall %6.3f s CPU summed over %u thread%s  (goal < 2 s)\n", "nearest-neighbour init (k=3)",
                init.wall, init.cpu, cores, cores == 1 ? "" : "s");
  }

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lfg4d-bench-splats";
  ensure_writable_dir(dir);
  const std::filesystem::path ply = dir / "splats.ply", plain = dir / "plain.bin";
  const size_t bytes = splat::inria_ply_header(gaussians.size()).size() + gaussians.size() * 62 * sizeof(float);
  const std::vector<char> block(4 << 20, 1);
  Timing export_ply, plain_write;
  for (int r = 0; r < repeats; ++r) {  // alternating, so neither profits from the other's flushes
    export_ply.run([&] {
      splat::write_3dgs_ply(ply, gaussians);
      sync_file(ply);
    });
    std::filesystem::remove(ply);
    plain_write.run([&] {
      std::ofstream out(plain, std::ios::binary);
      for (size_t left = bytes; left > 0; left -= std::min(left, block.size()))
        out.write(block.data(), static_cast<std::streamsize>(std::min(left, block.size())));
      out.close();
      sync_file(plain);
    });
    std::filesystem::remove(plain);
  }
  const double mb = static_cast<double>(bytes) / 1e6;
  std::printf("  %-34s %8.3f s wall %6.3f s CPU  %5.0f MB/s  (%.2fx the plain write of the same %.0f MB: %.0f MB/s, "
              "%.3f s CPU; both to %s with fsync)\n",
              "3DGS PLY export, 1 M Gaussians", export_ply.wall, export_ply.cpu, mb / export_ply.wall,
              plain_write.wall / export_ply.wall, mb, mb / plain_write.wall, plain_write.cpu, dir.string().c_str());
  std::filesystem::remove(dir);
}

}  // namespace splat_figures

void run_bench_fuse(const BenchFuseOptions& o) {
  SynthOptions so;
  so.seed = o.seed;
  so.frames = 9;
  so.width = 518;
  so.height = 294;
  std::printf("bench fuse: rendering the synthetic street (%d frames at %dx%d)...\n", so.frames, so.width, so.height);
  const SynthClip clip = render_synthetic_clip(so);
  Prediction window = clip.gt;
  window.frames.resize(6);
  window.observed = 6;
  const size_t n = window.pixels();
  const double points = static_cast<double>(n * window.frames.size());
  std::printf("one window: %zu frames x %zu pixels = %.2f M points, one core, best CPU time of %d\n", window.frames.size(), n,
              points / 1e6, o.repeats);

  // Baseline: one pass reading every point and its confidence.
  volatile float sink = 0;
  const double read_pass = best_cpu_seconds(o.repeats, [&] {
    float s = 0;
    for (const auto& f : window.frames)
      for (size_t i = 0; i < n; ++i) s += f.world_points[3 * i] + f.world_points[3 * i + 1] + f.world_points[3 * i + 2] + f.confidence[i];
    sink = s;
  });
  report("baseline: read every point once", points, read_pass, read_pass, "read pass");

  const fusion::FilterOptions filter;
  std::vector<uint8_t> keep;
  fusion::FilterCounts counts;
  const double filtering = best_cpu_seconds(o.repeats, [&] {
    for (const auto& f : window.frames) fusion::filter_frame(f, window.width, window.height, filter, keep, counts);
  });
  report("filter_frame", points, filtering, read_pass, "read pass");

  std::vector<fusion::AlignedFrame> aligned(window.frames.size());
  const double aligning = best_cpu_seconds(o.repeats, [&] {
    fusion::FilterCounts c;
    for (size_t k = 0; k < window.frames.size(); ++k) {
      fusion::filter_frame(window.frames[k], window.width, window.height, filter, keep, c);
      aligned[k] = fusion::align_frame(window.frames[k], window.width, window.height, fusion::Sim3{}, keep);
    }
  });
  report("align_frame (filter + to world)", points, aligning, read_pass, "read pass");

  size_t kept = 0;
  for (const auto& a : aligned)
    for (uint8_t v : a.keep) kept += v;
  const float voxel = 0.05f;  // 0.005 x the street's ~10 m median depth, fusion's default rule
  size_t voxels = 0;
  const double grid = best_cpu_seconds(o.repeats, [&] {
    fusion::VoxelGrid g(voxel);
    g.reserve(n);  // as fuse_prediction does: about one frame's pixels
    for (const auto& a : aligned) {
      g.begin_frame();
      const auto& f = *a.source;
      for (size_t i = 0; i < n; ++i)
        if (a.keep[i]) g.add(&a.world[3 * i], &f.image[3 * i], f.label(i), f.confidence[i]);
    }
    voxels = g.to_cloud().size();
  });
  const double map = best_cpu_seconds(std::max(1, o.repeats / 2), [&] {
    struct Acc {
      double x = 0, y = 0, z = 0;
      uint32_t r = 0, g = 0, b = 0, count = 0;
    };
    std::unordered_map<uint64_t, Acc> m;
    for (const auto& a : aligned) {
      const auto& f = *a.source;
      for (size_t i = 0; i < n; ++i) {
        if (!a.keep[i]) continue;
        const float* p = &a.world[3 * i];
        const auto key = (static_cast<uint64_t>(std::floor(p[0] / voxel) + (1 << 20)) << 42) |
                         (static_cast<uint64_t>(std::floor(p[1] / voxel) + (1 << 20)) << 21) |
                         static_cast<uint64_t>(std::floor(p[2] / voxel) + (1 << 20));
        Acc& acc = m[key];
        acc.x += p[0], acc.y += p[1], acc.z += p[2];
        acc.r += f.image[3 * i], acc.g += f.image[3 * i + 1], acc.b += f.image[3 * i + 2];
        ++acc.count;
      }
    }
    sink = static_cast<float>(m.size());
  });
  std::printf("  voxel fusion of %zu kept points into %zu voxels of %.3f:\n", kept, voxels, voxel);
  report("VoxelGrid (mean, colour, class, conf)", static_cast<double>(kept), grid, map, "std::unordered_map grid");
  std::printf("  %-34s %.4fx the read pass per point (goal: 20 M points/s on one core)\n", "",
              (read_pass / points) / (grid / static_cast<double>(kept)));
  report("filter + align + voxel fusion", points, aligning + grid, read_pass, "read pass");

  // Two windows sharing frames 3..5 of 9, the second moved by a similarity: the chaining fit.
  Prediction two = clip.gt;
  two.observed = 6;
  two.frames.clear();
  fusion::Sim3 moved;
  moved.scale = 1.7;
  moved.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  moved.translation = {1, -2, 3};
  for (int w = 0; w < 2; ++w)
    for (int k = 3 * w; k < 3 * w + 6; ++k) {
      PredictedFrame f = clip.gt.frames[k];
      f.window = w;
      if (w == 1) {
        f.cam_to_world = moved.apply_to_pose(f.cam_to_world);
        for (auto& v : f.local_points) v *= static_cast<float>(moved.scale);
        update_world_points(f);
      }
      two.frames.push_back(std::move(f));
    }
  fusion::ChainResult chain;
  const fusion::ChainOptions chain_options;
  const double chaining = best_cpu_seconds(o.repeats, [&] { chain = fusion::chain_windows(two, filter, chain_options); });
  const auto& a = chain.alignments[1];
  std::printf("  Sim(3) chaining of 2 windows sharing 3 frames: %.2f ms (%d correspondences, %.1f%% of the read pass "
              "over them), scale error %.1e\n",
              chaining * 1e3, a.correspondences, 100 * read_pass / 2 / chaining, std::abs(a.scale * moved.scale - 1));

  // Through the pipeline's fuse stage, timed inside it (the copy of the window that the run takes is not).
  pipeline::Options fuse_only;
  fuse_only.last = pipeline::Stage::Fuse;
  fuse_only.refine.mode = pose::RefineMode::Off;
  fusion::FuseReport fuse_report;
  double fusing = 1e300;
  for (int r = 0; r < std::max(1, o.repeats / 2); ++r) {
    pipeline::Result fused = pipeline::run(pipeline::Input::predicted(window, "bench window"), fuse_only);
    fusing = std::min(fusing, fused.seconds.fuse);
    fuse_report = std::move(fused.fuse_report);
  }
  report("fuse_prediction (whole window)", points, fusing, read_pass, "read pass");
  std::printf("    (%zu moving pixels tracked as objects, motion: %s)\n", fuse_report.moving_pixels,
              fuse_report.motion_source.c_str());
  splat_figures::run(o.repeats);
  (void)sink;
}

}  // namespace

void add_bench_fuse(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("fuse", "Fusion speed: filtering, voxel fusion and Sim(3) chaining of one 6-frame window at 294x518");
  auto o = std::make_shared<BenchFuseOptions>();
  cmd->add_option("--repeats", o->repeats, "Runs per measurement (best is reported)")->capture_default_str()->check(positive_number());
  cmd->add_option("--seed", o->seed, "Synthetic street seed")->capture_default_str();
  cmd->add_option("--pred", o->pred, "Instead: fuse this whole prediction (.npz) as lfg4d run does, through the pipeline")
      ->check(CLI::ExistingFile);
  cmd->callback([o] { o->pred.empty() ? run_bench_fuse(*o) : bench_fuse_clip(o->pred, o->repeats); });
}

}  // namespace lfg::app
