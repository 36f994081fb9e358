#include "recon/fusion/voxel_grid.h"

#include <algorithm>
#include <cmath>

#include "recon/error.h"

namespace lfg::fusion {

namespace {
constexpr uint64_t kEmpty = ~uint64_t{0};
// MurmurHash3's 64-bit finaliser: every key bit reaches the low bits used as the slot (a plain
// multiply leaves the high-order x coordinate out of them, so whole rows collide).
inline size_t slot_of(uint64_t key, size_t mask) {
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdull;
  key ^= key >> 33;
  key *= 0xc4ceb9fe1a85ec53ull;
  key ^= key >> 33;
  return static_cast<size_t>(key) & mask;
}
}  // namespace

VoxelGrid::VoxelGrid(float voxel_size) : voxel_size_(voxel_size), inv_size_(1.0f / voxel_size) {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size)) throw Error("voxel size must be positive, got " + std::to_string(voxel_size));
  keys_.assign(1 << 16, kEmpty);
  slots_.assign(keys_.size(), 0);
}

void VoxelGrid::grow() {
  std::vector<uint64_t> keys(keys_.size() * 2, kEmpty);
  std::vector<uint32_t> slots(keys.size(), 0);
  const size_t mask = keys.size() - 1;
  for (size_t s = 0; s < keys_.size(); ++s) {
    if (keys_[s] == kEmpty) continue;
    size_t j = slot_of(keys_[s], mask);
    while (keys[j] != kEmpty) j = (j + 1) & mask;
    keys[j] = keys_[s];
    slots[j] = slots_[s];
  }
  keys_.swap(keys);
  slots_.swap(slots);
}

VoxelGrid::Voxel& VoxelGrid::find_or_insert(uint64_t key, int32_t ix, int32_t iy, int32_t iz) {
  size_t mask = keys_.size() - 1;
  size_t j = slot_of(key, mask);
  while (keys_[j] != kEmpty) {
    if (keys_[j] == key) {
      last_key_ = key;
      last_index_ = slots_[j];
      return voxels_[last_index_];
    }
    j = (j + 1) & mask;
  }
  if ((voxels_.size() + 1) * 2 > keys_.size()) {  // keep the load below 1/2
    grow();
    mask = keys_.size() - 1;
    j = slot_of(key, mask);
    while (keys_[j] != kEmpty) j = (j + 1) & mask;
  }
  keys_[j] = key;
  slots_[j] = static_cast<uint32_t>(voxels_.size());
  Voxel v{};
  v.ix = ix;
  v.iy = iy;
  v.iz = iz;
  v.last_frame = -1;
  voxels_.push_back(v);
  last_key_ = key;
  last_index_ = slots_[j];
  return voxels_.back();
}

size_t VoxelGrid::memory_bytes() const {
  return keys_.capacity() * sizeof(uint64_t) + slots_.capacity() * sizeof(uint32_t) + voxels_.capacity() * sizeof(Voxel);
}

PointCloud VoxelGrid::to_cloud() const {
  PointCloud cloud;
  cloud.reserve(voxels_.size());
  for (const Voxel& v : voxels_) {
    const float inv = 1.0f / static_cast<float>(v.count);
    const Eigen::Vector3f p((static_cast<float>(v.ix) + v.sum[0] * inv) * voxel_size_,
                            (static_cast<float>(v.iy) + v.sum[1] * inv) * voxel_size_,
                            (static_cast<float>(v.iz) + v.sum[2] * inv) * voxel_size_);
    std::array<uint8_t, 3> rgb;
    for (int c = 0; c < 3; ++c) rgb[c] = static_cast<uint8_t>(std::lround(static_cast<float>(v.rgb[c]) * inv));
    const uint8_t label = static_cast<uint8_t>(std::max_element(v.labels.begin(), v.labels.end()) - v.labels.begin());
    cloud.push_back(p, rgb, label, v.confidence * inv, static_cast<uint16_t>(std::min<uint32_t>(v.count, UINT16_MAX)),
                    v.frames);
  }
  return cloud;
}

}  // namespace lfg::fusion
