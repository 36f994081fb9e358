#pragma once
// The 3DGS PLY of graphdeco-inria/gaussian-splatting: binary little endian, one vertex element of
// float properties x y z nx ny nz f_dc_0..2 f_rest_* opacity scale_0..2 rot_0..3, written with the
// exact header SIBR expects (no comments, no extra properties). Stored values are activations'
// inputs: opacity as a logit, scales as logs, rotation (w, x, y, z), colour as the SH DC coefficient.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// Higher SH bands per Gaussian: 3K values, K = (degree+1)^2 - 1, channel-major as in the file
// (f_rest_{c*K + j-1} is coefficient j of channel c). Empty means all zero.
struct ShRest {
  int degree = 0;
  std::vector<float> coefficients;
};

inline int sh_rest_per_gaussian(int degree) { return 3 * ((degree + 1) * (degree + 1) - 1); }

struct Ply3dgs {
  std::vector<Gaussian> gaussians;
  ShRest sh;
};

// The header, byte for byte: SH degree 3 is INRIA's (45 f_rest, 248 bytes per splat); degree 0
// omits f_rest (68 bytes per splat) and is read by viewers that parse the header (SIBR only when
// told the degree).
std::string inria_ply_header(size_t count, int sh_degree = 3);
// Size of the file write_3dgs_ply writes for `count` splats: the header plus 4 bytes per float.
uint64_t ply_3dgs_bytes(size_t count, int sh_degree = 3);

// Writes atomically. sh_rest, when given, must hold sh_rest_per_gaussian(sh_degree) values per Gaussian.
// Opacity is clamped to [1e-6, 1 - 1e-6] and scales to >= 1e-30 so every stored value is finite.
void write_3dgs_ply(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians, int sh_degree = 3,
                    const std::vector<float>* sh_rest = nullptr);

// Reads a 3DGS PLY (ours or any writer's: properties are found by name, extra float properties are
// ignored, f_rest_* sorted by index). Throws lfg::Error naming the file and what is wrong.
// Label and confidence, which the format does not carry, are left at their defaults.
Ply3dgs read_3dgs_ply(const std::filesystem::path& path);

}  // namespace lfg::splat
