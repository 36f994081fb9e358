#pragma once
// Where the network runs (`--device cpu|cuda|auto`); torch-free. On CUDA the transformer trunk runs
// in bfloat16 (inference: bf16 weights, as --bf16; training: bf16 autocast over fp32 weights) and
// every output comes back to the CPU for fusion, so the rest of the app never sees a device.
#include <string>

namespace lfg {

enum class Device { Cpu, Cuda };

// "cpu", "cuda" or "auto" (CUDA when LibTorch sees a CUDA device, else the CPU). Throws lfg::Error
// for "cuda" when this LibTorch was built without CUDA or sees no GPU, and for any other name.
Device resolve_device(const std::string& name);
const char* device_name(Device device);
// Whether this LibTorch was built with CUDA, and how many GPUs it sees (`lfg4d doctor`, gpu-check).
bool cuda_built();
int cuda_device_count();

}  // namespace lfg
