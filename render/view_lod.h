#pragma once
// Splats by distance from the camera, for `lfg4d render --video` on a CPU rasteriser: near the camera
// every splat, farther away the merged levels of splat/lod_set.h, the coarsest whose voxel still
// projects to at most `pixels` pixels. llvmpipe's cost grows with the splats drawn and the pixels they
// cover; far away a merged splat looks like the ones it stands for (docs/rendering.md, "Videos", has
// the measured speed and pictures). The scene is cut into cells; each cell takes one level.
#include <vector>

#include "render/camera.h"
#include "splat/lod_set.h"

namespace lfg::render {

class ViewLod {
 public:
  // LEVELS of splat/lod_set.h's lod_levels (level 0 first).
  explicit ViewLod(std::vector<splat::LodLevel> levels);
  // The splats to draw from CAMERA; cells wholly behind it are left out.
  std::vector<splat::Gaussian> select(const Camera& camera, float pixels) const;
  size_t levels() const { return levels_.size(); }

 private:
  struct Cell {
    Eigen::Vector3f lo, hi;
    std::vector<std::vector<uint32_t>> members;  // per level, indices into that level's splats
  };
  std::vector<splat::LodLevel> levels_;
  std::vector<Cell> cells_;
};

}  // namespace lfg::render
