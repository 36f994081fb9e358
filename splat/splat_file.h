#pragma once
// The `.splat` format of antimatter15/splat: no header, 32 bytes per splat (position f32x3, linear
// scale f32x3, RGBA u8x4, rotation u8x4 = q/|q|*128+128 in w x y z order), sorted by importance
// (scale volume x opacity, descending) so a streaming viewer shows the big opaque splats first.
#include <filesystem>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

inline constexpr size_t kSplatRecordBytes = 32;

// Importance of a splat for the file order: exp(s0+s1+s2) * sigmoid(opacity) = sx*sy*sz*opacity.
float splat_importance(const Gaussian& g);

// Writes atomically in importance order (ties keep the input order).
void write_splat_file(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians);

// Reads every record in file order; colour and opacity come back quantised to 1/255, rotation to
// 1/128 per component (then normalised). Throws lfg::Error naming the file when it is not a .splat.
std::vector<Gaussian> read_splat_file(const std::filesystem::path& path);

}  // namespace lfg::splat
