#pragma once
// The small LFG trained by the project (assets/lfg-small.safetensors, see assets/README.md), used by
// `lfg4d run` and `lfg4d view` when no --model is given. Torch-free.
#include <filesystem>

namespace lfg {

inline constexpr const char* kBundledModelFile = "lfg-small.safetensors";

// Where the bundled weights are, first match: beside the executable (assets/), an install tree
// (../share/lfg4d/), the source tree this binary was built from. When none exists, the source-tree
// path (so the error that follows names a sensible place).
std::filesystem::path bundled_model_path();

}  // namespace lfg
