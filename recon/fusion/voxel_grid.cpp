#include "recon/fusion/voxel_grid.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include "recon/error.h"

namespace lfg::fusion {

namespace {
constexpr size_t kInitialSlots = 1024;  // grids per moving cluster are small; the table doubles as needed
constexpr size_t kHugePage = size_t{2} << 20;
}  // namespace

void* VoxelGrid::allocate_bytes(size_t bytes) {
  const size_t align = bytes >= kHugePage ? kHugePage : 64;
  bytes = (bytes + align - 1) / align * align;  // aligned_alloc wants a multiple of the alignment
  void* p = std::aligned_alloc(align, bytes);
  if (!p) throw std::bad_alloc();
  if (align == kHugePage) madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without huge pages it still works
  return p;
}

VoxelGrid::VoxelGrid(float voxel_size) : voxel_size_(voxel_size), inv_size_(1.0f / voxel_size) {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size)) throw Error("voxel size must be positive, got " + std::to_string(voxel_size));
  rehash(kInitialSlots);
}

void VoxelGrid::rehash(size_t slots) const {
  Buffer<Slot> old = std::move(table_);
  const size_t old_slots = old ? mask_ + 1 : 0;
  table_ = allocate<Slot>(slots);
  std::memset(static_cast<void*>(table_.get()), 0xff, slots * sizeof(Slot));  // every index kEmptySlot
  mask_ = slots - 1;
  for (size_t s = 0; s < old_slots; ++s) {
    if (old[s].index == kEmptySlot) continue;
    size_t j = old[s].hash & mask_;
    while (table_[j].index != kEmptySlot) j = (j + 1) & mask_;
    table_[j] = old[s];
  }
}

void VoxelGrid::reserve(size_t voxels) {
  flush();
  size_t slots = mask_ + 1;
  while (slots < 2 * voxels) slots *= 2;
  if (slots > mask_ + 1) rehash(slots);
}

VoxelGrid::Voxel& VoxelGrid::append_record() const {
  const uint32_t index = count_;
  const uint32_t high = index >> kFirstBlockBits;
  // A new block starts at 0 and at every power of two from 2^10 on; it holds as many records as precede it.
  if (index == 0 || (high != 0 && (index & (index - 1)) == 0))
    blocks_.push_back(allocate<Voxel>(index == 0 ? size_t{1} << kFirstBlockBits : index));
  ++count_;
  Voxel& v = record(index);
  v = Voxel{};
  return v;
}

uint32_t VoxelGrid::find_or_insert(uint64_t key, uint64_t hash) const {
  size_t j = hash & mask_;
  for (; table_[j].index != kEmptySlot; j = (j + 1) & mask_)
    if (table_[j].hash == hash) return table_[j].index;
  if ((static_cast<size_t>(count_) + 1) * 2 > mask_ + 1) {  // keep the load at most 1/2: short probe runs
    rehash((mask_ + 1) * 2);
    for (j = hash & mask_; table_[j].index != kEmptySlot;) j = (j + 1) & mask_;
  }
  const uint32_t index = count_;
  table_[j] = Slot{hash, index};
  Voxel& v = append_record();
  v.key = key;
  v.last_frame = -1;
  return index;
}

void VoxelGrid::flush() const {
  const int n = pending_count_;
  pending_count_ = 0;
  // Pass 1: slot look-ups (their slots were prefetched by add()); prefetch the records they name.
  // Neighbouring pixels often share a voxel: a repeated key skips the look-up.
  uint64_t last_key = ~uint64_t{0};
  uint32_t last_index = 0;
  for (int k = 0; k < n; ++k) {
    Pending& q = pending_[k];
    if (q.key != last_key) {
      last_key = q.key;
      last_index = find_or_insert(q.key, q.hash);
      __builtin_prefetch(&record(last_index), 1);
    }
    q.index = last_index;
  }
  // Pass 2: accumulate.
  for (int k = 0; k < n; ++k) {
    const Pending& q = pending_[k];
    Voxel& v = record(q.index);
    v.sum[0] += q.offset[0];
    v.sum[1] += q.offset[1];
    v.sum[2] += q.offset[2];
    v.rgb[0] += q.rgb[0];
    v.rgb[1] += q.rgb[1];
    v.rgb[2] += q.rgb[2];
    v.confidence += q.confidence;
    ++v.count;
    if (q.label < kNumClasses && v.labels[q.label] < UINT16_MAX) ++v.labels[q.label];
    if (v.last_frame != frame_) {
      v.last_frame = frame_;
      if (v.frames < UINT16_MAX) ++v.frames;
    }
  }
}

size_t VoxelGrid::size() const {
  flush();
  return count_;
}

PointCloud VoxelGrid::to_cloud() const {
  flush();
  PointCloud cloud;  // filled in place: push_back's six capacity checks per point cost more than the rest
  cloud.position.resize(count_);
  cloud.color.resize(count_);
  cloud.label.resize(count_);
  cloud.confidence.resize(count_);
  cloud.observations.resize(count_);
  cloud.frame_count.resize(count_);
  for (uint32_t index = 0; index < count_; ++index) {
    const Voxel& v = record(index);
    const float inv = 1.0f / static_cast<float>(v.count);
    const auto corner = [&](int axis) {
      return static_cast<float>(static_cast<int32_t>((v.key >> (42 - 21 * axis)) & ((1u << 21) - 1)) - kLimit);
    };
    cloud.position[index] = Eigen::Vector3f((corner(0) + v.sum[0] * inv) * voxel_size_, (corner(1) + v.sum[1] * inv) * voxel_size_,
                                            (corner(2) + v.sum[2] * inv) * voxel_size_);
    for (int c = 0; c < 3; ++c)
      cloud.color[index][c] = static_cast<uint8_t>(static_cast<float>(v.rgb[c]) * inv + 0.5f);  // rounded: sums >= 0
    cloud.label[index] = static_cast<uint8_t>(std::max_element(v.labels.begin(), v.labels.end()) - v.labels.begin());
    cloud.confidence[index] = v.confidence * inv;
    cloud.observations[index] = static_cast<uint16_t>(std::min<uint32_t>(v.count, UINT16_MAX));
    cloud.frame_count[index] = v.frames;
  }
  return cloud;
}

}  // namespace lfg::fusion
