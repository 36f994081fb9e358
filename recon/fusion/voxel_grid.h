#pragma once
// A sparse voxel grid that fuses points from many frames: per occupied voxel the mean position and
// colour, the majority semantic class, the mean confidence, the number of pixels and of distinct
// frames. Memory grows with the occupied volume, not with the number of frames, so long clips stay
// bounded.
//
// Layout, chosen for speed (one frame's points hit ~1 M random voxels; each cache miss costs more
// than all the arithmetic of a point):
//  - records: one 64-byte record per voxel (one cache line, the packed key inside), in insertion order,
//    in blocks that double in size and never move (a growing std::vector spent more time copying and
//    page-faulting than fusing); large blocks ask the kernel for huge pages (fewer page faults and TLB misses);
//  - table: an open-addressing hash (linear probing) of 16-byte slots {full key hash, record index},
//    smaller than the records; a look-up and the table's growth never read a record (the hash
//    function is invertible, so the hash stands for the key);
//  - add() only queues a point and prefetches its hash slot; queued points are applied in batches
//    (first all slot look-ups, prefetching the records, then all accumulations), so the memory
//    latency of many points overlaps instead of adding up.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "recon/scene.h"
#include "recon/semantics.h"

namespace lfg::fusion {

class VoxelGrid {
 public:
  explicit VoxelGrid(float voxel_size);
  float voxel_size() const { return voxel_size_; }

  // Points added until the next call count as one frame for the distinct-frame count.
  void begin_frame() {
    flush();
    ++frame_;
  }
  // Adds one point (world xyz). Points beyond +-2^20 voxels from the origin (or not finite) are
  // refused (returns false).
  bool add(const float* xyz, const uint8_t* rgb, uint8_t label, float confidence) {
    const float fx = xyz[0] * inv_size_, fy = xyz[1] * inv_size_, fz = xyz[2] * inv_size_;
    const float lim = static_cast<float>(kLimit);
    if (!(std::abs(fx) < lim && std::abs(fy) < lim && std::abs(fz) < lim)) return false;
    const int32_t ix = floor_to_int(fx), iy = floor_to_int(fy), iz = floor_to_int(fz);
    Pending& q = pending_[pending_count_];
    q.key = pack(ix, iy, iz);
    q.hash = mix(q.key);
    q.offset[0] = fx - static_cast<float>(ix);
    q.offset[1] = fy - static_cast<float>(iy);
    q.offset[2] = fz - static_cast<float>(iz);
    q.confidence = confidence;
    q.rgb[0] = rgb[0];
    q.rgb[1] = rgb[1];
    q.rgb[2] = rgb[2];
    q.label = label;
    __builtin_prefetch(&table_[q.hash & mask_]);
    if (++pending_count_ == kBatch) flush();
    return true;
  }

  // Sizes the hash table for about `voxels` voxels (a hint: it grows past it as needed).
  void reserve(size_t voxels);
  size_t size() const;
  // The fused points (observations = pixels, frame_count = distinct frames), in insertion order.
  PointCloud to_cloud() const;

 private:
  static constexpr int32_t kLimit = 1 << 20;
  static constexpr int kBatch = 64;
  struct alignas(64) Voxel {
    uint64_t key;
    float sum[3];  // offsets inside the voxel, in voxel units (keeps float precision far from the origin)
    uint32_t rgb[3];
    float confidence;
    uint32_t count;
    int32_t last_frame;
    uint16_t frames;
    std::array<uint16_t, kNumClasses> labels;
  };
  struct Slot {
    uint64_t hash;   // mix(key): mix is a bijection, so equal hashes are equal keys (no record is read)
    uint32_t index;  // record index; kEmptySlot when free
  };
  struct Pending {
    uint64_t key, hash;
    float offset[3], confidence;
    uint8_t rgb[3], label;
    uint32_t index;
  };
  static constexpr uint32_t kEmptySlot = ~uint32_t{0};
  static constexpr int kFirstBlockBits = 10;  // block 0 holds 2^10 records, block b >= 1 holds 2^(9+b)
  struct FreeDeleter {
    void operator()(void* p) const { std::free(p); }
  };
  template <class T>
  using Buffer = std::unique_ptr<T[], FreeDeleter>;
  // Uninitialised, cache-line aligned storage for n values; huge-page aligned and advised when large.
  template <class T>
  static Buffer<T> allocate(size_t n) {
    return Buffer<T>(static_cast<T*>(allocate_bytes(n * sizeof(T))));
  }
  static void* allocate_bytes(size_t bytes);

  // Record `index`: block b >= 1 starts at 2^(9+b), so b is the bit length of index >> 10.
  Voxel& record(uint32_t index) const {
    const uint32_t high = index >> kFirstBlockBits;
    if (high == 0) return blocks_[0][index];
    const int b = 32 - __builtin_clz(high);
    return blocks_[b][index - (1u << (kFirstBlockBits + b - 1))];
  }
  Voxel& append_record() const;

  // Exact floor for |f| < 2^20 without a libm call (plain x86-64 has no SSE4.1 round instruction).
  static int32_t floor_to_int(float f) {
    const int32_t i = static_cast<int32_t>(f);
    return i - (f < static_cast<float>(i));
  }
  static uint64_t pack(int32_t x, int32_t y, int32_t z) {
    return (static_cast<uint64_t>(x + kLimit) << 42) | (static_cast<uint64_t>(y + kLimit) << 21) |
           static_cast<uint64_t>(z + kLimit);
  }
  // MurmurHash3's 64-bit finaliser, a bijection: every key bit reaches the low bits used as the slot
  // (a plain multiply leaves the high-order x coordinate out of them, so whole rows collide).
  static uint64_t mix(uint64_t key) {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdull;
    key ^= key >> 33;
    key *= 0xc4ceb9fe1a85ec53ull;
    key ^= key >> 33;
    return key;
  }
  // Applies the queued points (const callers see the grid complete: the queue is mutable state).
  void flush() const;
  uint32_t find_or_insert(uint64_t key, uint64_t hash) const;
  void rehash(size_t slots) const;

  float voxel_size_, inv_size_;
  int32_t frame_ = 0;
  mutable Buffer<Slot> table_;
  mutable size_t mask_ = 0;  // table size - 1
  mutable std::vector<Buffer<Voxel>> blocks_;
  mutable uint32_t count_ = 0;  // records in use
  mutable std::array<Pending, kBatch> pending_;
  mutable int pending_count_ = 0;
};

}  // namespace lfg::fusion
