#include "splat/morton_order.h"

#include <algorithm>

namespace lfg::splat {
namespace {

// The 10 low bits of V spread to every third bit.
uint32_t spread_bits(uint32_t v) {
  v &= 0x3ff;
  v = (v | (v << 16)) & 0x030000ff;
  v = (v | (v << 8)) & 0x0300f00f;
  v = (v | (v << 4)) & 0x030c30c3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

}  // namespace

void sort_morton(std::vector<uint32_t>& indices, const std::vector<Gaussian>& gaussians) {
  if (indices.empty()) return;
  Eigen::Vector3f lo = gaussians[indices[0]].position, hi = lo;
  for (uint32_t i : indices) {
    lo = lo.cwiseMin(gaussians[i].position);
    hi = hi.cwiseMax(gaussians[i].position);
  }
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(1e-20f);
  std::vector<std::pair<uint32_t, uint32_t>> keyed(indices.size());
  for (size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector3f u = ((gaussians[indices[k]].position - lo).cwiseQuotient(extent) * 1023.0f).cwiseMax(0.0f);
    const auto cell = [&](int a) { return static_cast<uint32_t>(std::min(1023.0f, u[a])); };
    keyed[k] = {spread_bits(cell(0)) | (spread_bits(cell(1)) << 1) | (spread_bits(cell(2)) << 2), indices[k]};
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t k = 0; k < keyed.size(); ++k) indices[k] = keyed[k].second;
}

}  // namespace lfg::splat
