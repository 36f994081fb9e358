#include "recon/model/runtime_info.h"

#include <ATen/Parallel.h>
#include <link.h>
#include <torch/version.h>

#include <filesystem>
#include <thread>

namespace lfg {

TorchRuntimeInfo torch_runtime_info() {
  TorchRuntimeInfo info;
  info.torch_version = TORCH_VERSION;
  info.intra_op_threads = at::get_num_threads();
  info.parallel_info = at::get_parallel_info();
  return info;
}

void set_torch_threads(int threads) {
  at::set_num_threads(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

std::string loaded_blas() {
  std::string found;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        if (name.find("blas") != std::string::npos || name.find("mkl") != std::string::npos) {
          std::error_code ec;
          auto real = std::filesystem::canonical(name, ec);
          auto& out = *static_cast<std::string*>(data);
          if (!out.empty()) out += ", ";
          out += ec ? name : real.string();
        }
        return 0;
      },
      &found);
  return found.empty() ? "none loaded" : found;
}

}  // namespace lfg

#include <ATen/ATen.h>
#include <chrono>

namespace lfg {

double measure_sgemm_gflops(int n) {
  at::NoGradGuard no_grad;
  const at::Tensor a = at::randn({n, n}), b = at::randn({n, n});
  at::Tensor c = at::mm(a, b);  // warm-up
  double best = 1e30;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    c = at::mm(a, b);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}

}  // namespace lfg
