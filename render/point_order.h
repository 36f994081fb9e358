#pragma once
// A draw order for opaque points that keeps neighbours in space next to each other (3D Morton / Z-order
// over the points' bounding box). llvmpipe bins every point into screen tiles and each tile then reads
// its points' setup data back: in random order those reads miss the cache, in Z-order they stream
// (3 to 4x faster for 1 M points). Depth-tested opaque points look the same in any order, except where
// two of them have exactly the same depth at a pixel.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "render/layers.h"

namespace lfg::render {

// Indices of POSITIONS in Z-order of their cells on a 1024^3 grid over the bounding box (a permutation;
// non-finite positions go to the first cell).
std::vector<uint32_t> locality_order(const std::vector<Eigen::Vector3f>& positions);

// Puts LAYER's points (and colours, white where missing) in locality_order and marks it so, so a
// worker thread can do it instead of the point pass's upload on the GL thread.
void order_for_locality(PointLayer& layer);

}  // namespace lfg::render
