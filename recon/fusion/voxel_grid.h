#pragma once
// A sparse voxel grid that fuses points from many frames: per occupied voxel the mean position and
// colour, the majority semantic class, the mean confidence, the number of pixels and of distinct
// frames. Memory grows with the occupied volume, not with the number of frames (open-addressing hash
// on packed integer voxel coordinates), so long clips stay bounded.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "recon/scene.h"
#include "recon/semantics.h"

namespace lfg::fusion {

class VoxelGrid {
 public:
  explicit VoxelGrid(float voxel_size);
  float voxel_size() const { return voxel_size_; }

  // Points added until the next call count as one frame for the distinct-frame count.
  void begin_frame() { ++frame_; }
  // Adds one point (world xyz). Points beyond +-2^20 voxels from the origin are refused (returns false).
  bool add(const float* xyz, const uint8_t* rgb, uint8_t label, float confidence) {
    const float inv = inv_size_;
    const float fx = xyz[0] * inv, fy = xyz[1] * inv, fz = xyz[2] * inv;
    const float lim = static_cast<float>(kLimit);
    if (!(std::abs(fx) < lim && std::abs(fy) < lim && std::abs(fz) < lim)) return false;
    const int32_t ix = static_cast<int32_t>(std::floor(fx)), iy = static_cast<int32_t>(std::floor(fy)),
                  iz = static_cast<int32_t>(std::floor(fz));
    const uint64_t key = pack(ix, iy, iz);
    Voxel& v = key == last_key_ ? voxels_[last_index_] : find_or_insert(key, ix, iy, iz);
    v.sum[0] += fx - static_cast<float>(ix);
    v.sum[1] += fy - static_cast<float>(iy);
    v.sum[2] += fz - static_cast<float>(iz);
    v.rgb[0] += rgb[0];
    v.rgb[1] += rgb[1];
    v.rgb[2] += rgb[2];
    v.confidence += confidence;
    ++v.count;
    if (label < kNumClasses && v.labels[label] < UINT16_MAX) ++v.labels[label];
    if (v.last_frame != frame_) {
      v.last_frame = frame_;
      if (v.frames < UINT16_MAX) ++v.frames;
    }
    return true;
  }

  size_t size() const { return voxels_.size(); }
  size_t memory_bytes() const;
  // The fused points (observations = pixels, frame_count = distinct frames), in insertion order.
  PointCloud to_cloud() const;

 private:
  static constexpr int32_t kLimit = 1 << 20;
  struct Voxel {
    int32_t ix, iy, iz;
    float sum[3];       // offsets inside the voxel, in voxel units (keeps float precision)
    uint32_t rgb[3];
    float confidence;
    uint32_t count;
    int32_t last_frame;
    uint16_t frames;
    std::array<uint16_t, kNumClasses> labels;
  };
  static uint64_t pack(int32_t x, int32_t y, int32_t z) {
    return (static_cast<uint64_t>(x + kLimit) << 42) | (static_cast<uint64_t>(y + kLimit) << 21) |
           static_cast<uint64_t>(z + kLimit);
  }
  Voxel& find_or_insert(uint64_t key, int32_t ix, int32_t iy, int32_t iz);
  void grow();

  float voxel_size_, inv_size_;
  int32_t frame_ = 0;
  uint64_t last_key_ = ~uint64_t{0};
  uint32_t last_index_ = 0;
  std::vector<uint64_t> keys_;   // hash slots; ~0 = empty
  std::vector<uint32_t> slots_;  // index into voxels_
  std::vector<Voxel> voxels_;
};

}  // namespace lfg::fusion
