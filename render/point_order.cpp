#include "render/point_order.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lfg::render {
namespace {

// The 10 low bits of V spread to every third bit.
uint32_t spread_bits(uint32_t v) {
  v &= 0x3ff;
  v = (v | v << 16) & 0x030000ffu;
  v = (v | v << 8) & 0x0300f00fu;
  v = (v | v << 4) & 0x030c30c3u;
  v = (v | v << 2) & 0x09249249u;
  return v;
}

// A grid cell coordinate in [0, 1023]; NaN goes to 0.
uint32_t cell(float v, float lo, float scale) {
  const float q = (v - lo) * scale;
  return static_cast<uint32_t>(q >= 0 ? std::min(q, 1023.0f) : 0.0f);
}

}  // namespace

std::vector<uint32_t> locality_order(const std::vector<Eigen::Vector3f>& positions) {
  const size_t n = positions.size();
  Eigen::Array3f lo = Eigen::Array3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (const auto& p : positions)
    if (p.allFinite()) {
      lo = lo.min(p.array());
      hi = hi.max(p.array());
    }
  const Eigen::Array3f size = (hi - lo).max(1e-12f);
  const Eigen::Array3f scale = lo.allFinite() ? (1023.0f / size).eval() : Eigen::Array3f::Zero().eval();
  std::vector<uint32_t> key(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = positions[i];
    key[i] = spread_bits(cell(p.x(), lo.x(), scale.x())) | spread_bits(cell(p.y(), lo.y(), scale.y())) << 1 |
             spread_bits(cell(p.z(), lo.z(), scale.z())) << 2;
  }
  // Two counting-sort passes of 15 bits each over the 30-bit codes (least significant first).
  constexpr uint32_t kBins = 1u << 15, kMask = kBins - 1;
  std::vector<uint32_t> low(kBins, 0), high(kBins, 0);
  for (uint32_t k : key) {
    ++low[k & kMask];
    ++high[k >> 15];
  }
  uint32_t sum_low = 0, sum_high = 0;
  for (uint32_t b = 0; b < kBins; ++b) {
    const uint32_t l = low[b], h = high[b];
    low[b] = sum_low;
    high[b] = sum_high;
    sum_low += l;
    sum_high += h;
  }
  std::vector<uint32_t> by_low(n), order(n);
  for (size_t i = 0; i < n; ++i) by_low[low[key[i] & kMask]++] = static_cast<uint32_t>(i);
  for (uint32_t i : by_low) order[high[key[i] >> 15]++] = i;
  return order;
}

void order_for_locality(PointLayer& layer) {
  if (layer.in_locality_order) return;
  const std::vector<uint32_t> order = locality_order(layer.positions);
  std::vector<Eigen::Vector3f> positions(order.size());
  std::vector<std::array<uint8_t, 3>> colors(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    positions[i] = layer.positions[order[i]];
    colors[i] = order[i] < layer.colors.size() ? layer.colors[order[i]] : std::array<uint8_t, 3>{255, 255, 255};
  }
  layer.positions = std::move(positions);
  layer.colors = std::move(colors);
  layer.in_locality_order = true;
}

}  // namespace lfg::render
