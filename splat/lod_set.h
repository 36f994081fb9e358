#pragma once
// A level-of-detail set as SuperSplat streams it (splat-transform's `lod-meta.json` output):
//   DIR/lod-meta.json   {"version": 1, "count", "counts": [per level], "lodLevels", "filenames": [...],
//                        "tree": a binary tree of nodes {"bound": {"min", "max"}, "children": [a, b]},
//                        whose leaves hold {"lods": {"L": {"file", "offset", "count"}}}}
//   DIR/L_F/meta.json   SOG units (splat/sog_file.h): level L's splats of one or more leaves, each
//                       leaf's run at its offset, in Morton order within the run
// Level 0 is every splat; each next level merges the one before's splats in voxels, the smallest
// that bring them to at most a quarter of their number, one Gaussian per voxel matching their opacity-weighted mean,
// covariance and colour. A viewer loads the coarse levels for distant leaves and level 0 near the
// camera, so scenes of millions of splats open at once; for under 1 M a single .sog is as good.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

struct LodOptions {
  int levels = 4;
  size_t leaf_splats = 64 * 1024;   // the tree splits a node holding more (all levels counted)
  size_t unit_splats = 512 * 1024;  // a unit file takes leaves' runs until it holds more (splat-transform's)
};

struct LodSummary {
  std::vector<size_t> counts;  // splats per level
  size_t files = 0;            // SOG units
};

// Writes the set into DIR (created when missing), every file atomically, lod-meta.json last.
// Throws lfg::Error naming the file that failed.
LodSummary write_lod_set(const std::filesystem::path& dir, const std::vector<Gaussian>& gaussians,
                         const LodOptions& options = {});

// One coarser level: GAUSSIANS merged in cubic voxels of side VOXEL (as described above).
std::vector<Gaussian> merge_in_voxels(const std::vector<Gaussian>& gaussians, float voxel);

// The levels themselves (also what `lfg4d render --video` draws far from the camera): level 0 is
// GAUSSIANS with voxel 0, each next one merged in voxels of the side given.
struct LodLevel {
  std::vector<Gaussian> splats;
  float voxel = 0;
};
std::vector<LodLevel> lod_levels(const std::vector<Gaussian>& gaussians, int levels);

}  // namespace lfg::splat
