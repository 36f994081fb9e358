#pragma once
// Niantic's SPZ (github.com/nianticlabs/spz), version 3: one gzip stream of a 16-byte header
// (magic "NGSP", version, count, SH degree, fractional bits, flags) and the attributes in blocks:
// positions as 24-bit fixed point, opacity u8, colour u8 (SH DC x 0.15 + 0.5), log scale u8
// ((ln s + 10) x 16), rotation as the smallest three quaternion components (10 bits each, 2 bits for
// which is largest). Coordinates are stored as they are: the fused world (OpenCV's right, down,
// forward), as in splats_static.ply. SPZ's README names right-up-back its default, but Niantic's own
// ply_to_spz stores PLY axes unconverted, and so do splat-transform 3 and SuperSplat
// (nianticlabs/spz#84, playcanvas/splat-transform#230); splat-transform 2.x still turned SPZ files
// 180 degrees about x on reading.
// About 20 bytes a splat before gzip; no higher SH bands (lfg4d's splats carry none).
#include <filesystem>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// Writes atomically. The fractional bits are the most that keep every centre within 24 bits
// (SPZ's reference writer always takes 12, which rounds a small model-unit scene to coarse steps).
// Throws lfg::Error naming PATH when a centre is not finite.
void write_spz(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians);

// Reads versions 2 and 3 (gzip); version 4 (zstd) and SH bands above 0 are refused or dropped
// respectively, with the reason. Throws lfg::Error naming PATH.
std::vector<Gaussian> read_spz(const std::filesystem::path& path);

}  // namespace lfg::splat
