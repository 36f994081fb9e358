#pragma once
// What LibTorch runs on, for `lfg4d doctor` and benchmark headers; no torch headers here.
#include <string>

#include "recon/model/device.h"

namespace lfg {

struct TorchRuntimeInfo {
  std::string torch_version;
  int intra_op_threads = 0;
  std::string parallel_info;  // at::get_parallel_info(): OpenMP, MKL, ...
};
TorchRuntimeInfo torch_runtime_info();

// Sets how this process runs LibTorch on the CPU: `threads` intra-op threads (0 = all cores), the
// BLAS library's own thread pool kept to one thread unless OPENBLAS_NUM_THREADS is set, and glibc
// malloc told to keep freed memory for reuse. The .cpp says why and what it gains.
void configure_torch_cpu(int threads);
// After configure_torch_cpu, for a network whose transformer is `width` wide: OpenBLAS gets LibTorch's
// thread count for a wide one (full-size pi3, 1024), one thread otherwise; OPENBLAS_NUM_THREADS still wins.
void fit_blas_threads_to_network(int width);

// OpenBLAS's own thread count, or 0 when the BLAS loaded is not OpenBLAS.
int openblas_threads();

// The BLAS library this process has loaded (resolved path of libblas.so.3 or an OpenBLAS/MKL
// library), or "none loaded".
std::string loaded_blas();

// The resolved path of the library whose sgemm_ this process calls, which is where LibTorch's float
// matmuls on the CPU run, or "" when none is loaded. It should be the loaded libblas.so.3: a library
// loaded earlier that also defines sgemm_ (Debian's Ceres brings ATLAS's) would take its calls.
std::string sgemm_library();

}  // namespace lfg

namespace lfg {
// Achieved GFLOP/s of an n x n float matmul through LibTorch on `device` (best of a few runs): the
// baseline every model benchmark is reported against.
double measure_sgemm_gflops(int n = 1024, Device device = Device::Cpu);
}  // namespace lfg
