// `lfg4d doctor`: what this installation runs on, so a slow or broken setup is easy to diagnose.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <spdlog/version.h>

#include <iostream>
#include <thread>

#include "app/commands.h"
#include "recon/model/runtime_info.h"
#include "render/gl_context.h"

namespace lfg::app {
namespace {

// Which GL contexts work here (window, OSMesa, EGL surfaceless), with what GL, or why not.
void print_gl_contexts(std::ostream& out) {
  out << "GL contexts:\n";
  for (const auto& p : render::probe_contexts())
    out << "  " << render::context_kind_name(p.kind) << ": "
        << (p.ok ? p.info.version + " | " + p.info.renderer + " | GLSL " + p.info.glsl : "unavailable: " + p.error) << "\n";
}

}  // namespace

void add_doctor(CLI::App& root) {
  auto* cmd = root.add_subcommand("doctor", "Print the BLAS, threads, GL contexts and library versions in use");
  cmd->callback([] {
    configure_torch_cpu(0);  // as every command that runs the network does, so the figures below are theirs
    const auto torch = torch_runtime_info();
    const int blas_threads = openblas_threads();
    std::cout << "lfg4d " << LFG_VERSION << "\n"
              << "cores:         " << std::thread::hardware_concurrency() << "\n"
              << "torch threads: " << torch.intra_op_threads << "\n"
              << "BLAS:          " << loaded_blas() << "\n"
              << "sgemm_ from:   " << sgemm_library()
              << (sgemm_library().find("atlas") != std::string::npos
                      ? "  (ATLAS, not OpenBLAS: a library linked before LibTorch's libblas.so.3 brought it; see docs/performance.md)"
                      : "")
              << "\n";
    if (blas_threads > 0)
      std::cout << "BLAS threads:  " << blas_threads << " (OpenBLAS's own pool; OPENBLAS_NUM_THREADS sets it)\n";
    const double gflops = measure_sgemm_gflops(1024);
    std::cout << "sgemm 1024:    " << static_cast<int>(gflops) << " GFLOP/s"
              << (gflops < 20 ? "  (slow: install libopenblas0-pthread; the reference BLAS is ~10x slower)" : "") << "\n";
    std::cout << "LibTorch:      " << torch.torch_version << "\n"
              << "CUDA:          "
              << (cuda_built() ? std::to_string(cuda_device_count()) + " GPU(s) visible" : "not in this LibTorch build")
              << "\n"
              << "OpenCV:        " << CV_VERSION << "\n"
              << "Eigen:         " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\n"
              << "spdlog:        " << SPDLOG_VER_MAJOR << "." << SPDLOG_VER_MINOR << "." << SPDLOG_VER_PATCH << "\n"
              << "nlohmann-json: " << NLOHMANN_JSON_VERSION_MAJOR << "." << NLOHMANN_JSON_VERSION_MINOR << "."
              << NLOHMANN_JSON_VERSION_PATCH << "\n";
    std::cout << "parallel:\n" << torch.parallel_info;
    print_gl_contexts(std::cout);
  });
}

}  // namespace lfg::app
