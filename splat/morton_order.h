#pragma once
// Z-order (Morton) of splat centres, so neighbours in space are neighbours in a file: what lets SOG's
// lossless images compress (splat/sog_file.h) and what splat-transform does before writing them.
#include <cstdint>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// Sorts INDICES (into GAUSSIANS) by the Morton code of their centres, 10 bits per axis over the
// bounding box of those centres alone; equal codes keep their order.
void sort_morton(std::vector<uint32_t>& indices, const std::vector<Gaussian>& gaussians);

}  // namespace lfg::splat
