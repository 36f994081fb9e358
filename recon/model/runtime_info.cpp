#include "recon/model/runtime_info.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <link.h>
#include <torch/version.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "recon/thread_count.h"

namespace lfg {

TorchRuntimeInfo torch_runtime_info() {
  TorchRuntimeInfo info;
  info.torch_version = TORCH_VERSION;
  info.intra_op_threads = at::get_num_threads();
  info.parallel_info = at::get_parallel_info();
  return info;
}

namespace {

// Debian's LibTorch calls the pthreads build of OpenBLAS, whose worker pool spin-yields between calls
// (a quarter of a training step's CPU time was sched_yield in perf) and competes with LibTorch's own
// intra-op threads and the trainer's render thread. LibTorch parallelises the work itself, so BLAS gets
// one thread. Looked up at run time: the symbol exists only when OpenBLAS is the BLAS loaded.
void set_blas_threads(int threads) {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;  // the user's choice stands
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(threads);
}

// LibTorch's CPU allocator frees and re-allocates multi-MB activations on every op; glibc returns large
// blocks to the kernel (mmap threshold, heap trimming), so each one is page-faulted and zeroed again
// (14% of a training step in perf). Keeping freed memory in the heap costs only that the process's peak
// heap stays resident until it exits.
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
}

}  // namespace

// Together, on the 2-core machine (while ATLAS still did the float matmuls, docs/performance.md): a training
// step of the bundled model 0.47 -> 0.19 s, one 518x294 window of it 2.59 -> 0.54 s.
void configure_torch_cpu(int threads) {
  static std::once_flag once;
  std::call_once(once, [] {
    set_blas_threads(1);
    keep_freed_memory();
  });
  at::set_num_threads(usable_threads(threads));
}

// A network 512 or more wide is the exception to one BLAS thread: each of its matmuls runs long enough
// that OpenBLAS's threads have work rather than spin. Measured on the 2-core machine, one 518x294 window
// (`lfg4d bench model --full`, back to back): the full-size pi3 55.4 s with one BLAS thread, 36.1 s with
// two; the small LFG (64 wide) 0.87 s with one, 1.52 s with two.
void fit_blas_threads_to_network(int width) { set_blas_threads(width >= 512 ? at::get_num_threads() : 1); }

int openblas_threads() {
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return get ? get() : 0;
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

std::string sgemm_library() {
  void* symbol = dlsym(RTLD_DEFAULT, "sgemm_");
  Dl_info info{};
  if (symbol == nullptr || dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "";
  std::error_code ec;
  const auto real = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? info.dli_fname : real.string();
}

}  // namespace lfg

#include <ATen/ATen.h>
#include <torch/cuda.h>

#include <chrono>

namespace lfg {

double measure_sgemm_gflops(int n, Device device) {
  at::NoGradGuard no_grad;
  const auto on = at::TensorOptions().device(device == Device::Cuda ? at::kCUDA : at::kCPU);
  const at::Tensor a = at::randn({n, n}, on), b = at::randn({n, n}, on);
  at::Tensor c = at::mm(a, b);  // warm-up
  if (device == Device::Cuda) torch::cuda::synchronize();
  double best = 1e30;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    c = at::mm(a, b);
    if (device == Device::Cuda) torch::cuda::synchronize();  // kernels run asynchronously
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}

}  // namespace lfg
