#pragma once
// The weights shipped in assets/, located the same way wherever the binary runs. Torch-free.
//  - The small LFG trained by the project (assets/lfg-small.safetensors, see assets/README.md), used
//    by `lfg4d run` and `lfg4d view` when no --model is given.
//  - The street-scene teacher, ESPNetv2 trained on Cityscapes by its authors
//    (assets/teachers/espnetv2-s2.0-cityscapes.safetensors, provenance and notices in
//    assets/teachers/NOTICE.md), used by `lfg4d segment` when no --teacher is given.
#include <filesystem>

namespace lfg {

inline constexpr const char* kBundledModelFile = "lfg-small.safetensors";
inline constexpr const char* kBundledTeacherFile = "teachers/espnetv2-s2.0-cityscapes.safetensors";

// Where a file of assets/ is, first match: beside the executable (assets/), an install tree
// (../share/lfg4d/), the source tree this binary was built from. When none exists, the source-tree
// path (so the error that follows names a sensible place).
std::filesystem::path bundled_asset_path(const std::filesystem::path& relative);

inline std::filesystem::path bundled_model_path() { return bundled_asset_path(kBundledModelFile); }
inline std::filesystem::path bundled_teacher_path() { return bundled_asset_path(kBundledTeacherFile); }

}  // namespace lfg
