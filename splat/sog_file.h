#pragma once
// PlayCanvas's SOG (version 2, as @playcanvas/splat-transform writes and SuperSplat reads): each
// attribute quantised into the texels of a lossless WebP image, texel i being splat i, with a
// meta.json that says how to decode them:
//   means_l.webp, means_u.webp  low and high bytes of 16-bit centres, per axis between mins and maxs
//                               of sign(x) ln(|x| + 1)
//   quats.webp                  smallest three quaternion components (8 bits each) and, in alpha,
//                               252 + which component was largest
//   scales.webp                 per axis, an index into a 256-entry codebook of log scales
//   sh0.webp                    per channel, an index into a 256-entry codebook of SH DC values;
//                               alpha = opacity
// The images are W x H with W = ceil(sqrt(n) / 4) * 4, H = ceil(n / W / 4) * 4. Splats should be in
// Morton order (splat/morton_order.h), which is what makes the images compress. No higher SH bands.
// A `.sog` file is a ZIP of meta.json and the images; a path named meta.json writes them as files.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// Writes GAUSSIANS[ORDER[0]], GAUSSIANS[ORDER[1]], ... atomically (each file of the folder form).
// Throws lfg::Error naming PATH.
void write_sog(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians,
               const std::vector<uint32_t>& order);
// The same in Morton order.
void write_sog(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians);

// Reads a `.sog` bundle or a meta.json with its images (version 2). Throws lfg::Error naming PATH.
std::vector<Gaussian> read_sog(const std::filesystem::path& path);

// The 256 centroids of 1D k-means over VALUES (ascending) and each value's nearest one: SOG's
// codebooks. Fewer distinct values than 256 are each their own centroid.
struct Codebook {
  std::vector<float> centroids;
  std::vector<uint8_t> labels;
};
Codebook quantize_256(const std::vector<float>& values);

}  // namespace lfg::splat
