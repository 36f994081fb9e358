#include "recon/model/device.h"

#include <ATen/Context.h>
#include <torch/cuda.h>
#include <torch/version.h>

#include "recon/error.h"

namespace lfg {

bool cuda_built() { return at::hasCUDA(); }

int cuda_device_count() { return static_cast<int>(torch::cuda::device_count()); }

Device resolve_device(const std::string& name) {
  if (name == "cpu") return Device::Cpu;
  if (name == "auto") return torch::cuda::is_available() ? Device::Cuda : Device::Cpu;
  if (name != "cuda") throw Error("--device " + name + ": not one of cpu, cuda, auto");
  if (!cuda_built())
    throw Error(std::string("--device cuda: this build's LibTorch ") + TORCH_VERSION +
                " has no CUDA (docs/gpus-and-distributed.md, \"Building against another LibTorch\"); use --device cpu or auto");
  if (!torch::cuda::is_available())
    throw Error("--device cuda: LibTorch has CUDA but sees no GPU (driver, CUDA_VISIBLE_DEVICES?); use --device cpu or auto");
  return Device::Cuda;
}

const char* device_name(Device device) { return device == Device::Cuda ? "cuda" : "cpu"; }

}  // namespace lfg

#include <ATen/autocast_mode.h>

#include "recon/model/net.h"

namespace lfg::net {

torch::Device torch_device(Device device, int index) {
  if (device == Device::Cpu) return torch::kCPU;
  return index < 0 ? torch::Device(torch::kCUDA) : torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(index));
}

// The C++ autocast switches changed in LibTorch 2.4 (per device type instead of "gpu" only).
#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 4)
#define LFG_AUTOCAST_PER_DEVICE 1
#endif

CudaAutocast::CudaAutocast(const torch::Device& device) : active_(device.is_cuda()) {
  if (!active_) return;
#ifdef LFG_AUTOCAST_PER_DEVICE
  previous_ = at::autocast::is_autocast_enabled(at::kCUDA);
  at::autocast::set_autocast_enabled(at::kCUDA, true);
  at::autocast::set_autocast_dtype(at::kCUDA, at::kBFloat16);
#else
  previous_ = at::autocast::is_enabled();
  at::autocast::set_enabled(true);
  at::autocast::set_autocast_gpu_dtype(at::kBFloat16);
#endif
  at::autocast::increment_nesting();
}

CudaAutocast::~CudaAutocast() {
  if (!active_) return;
  if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();  // the bf16 weight copies
#ifdef LFG_AUTOCAST_PER_DEVICE
  at::autocast::set_autocast_enabled(at::kCUDA, previous_);
#else
  at::autocast::set_enabled(previous_);
#endif
}

}  // namespace lfg::net
