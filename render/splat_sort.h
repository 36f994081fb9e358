#pragma once
// Depth order of splats for "over" blending (far to near), by a 16-bit counting sort of view depth:
// O(N + 65536), equal keys keep input order. SplatSorter redoes it on a worker thread whenever the view
// direction or the moving splats change, while drawing goes on with the last finished order. Static
// and moving splats are sorted together, so they blend in one exact far-to-near order.
#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace lfg::render {

// Indices of POSITIONS sorted far to near along the view's depth row (world_to_camera row 2). Depths
// are quantised to 16 bits over their range, so only splats closer in depth than range/65536 can
// swap; ties keep input order. SCRATCH avoids reallocating between frames.
struct SortScratch {
  std::vector<float> depth;
  std::vector<uint16_t> key;
  std::vector<uint32_t> histogram;
};
void sort_far_to_near(const std::vector<Eigen::Vector3f>& positions, const Eigen::Vector4f& depth_row,
                      std::vector<uint32_t>& order, SortScratch& scratch);
// The same over STATIC_POSITIONS followed by DYNAMIC_POSITIONS (numbered from static_positions.size()),
// without concatenating them.
void sort_far_to_near(const std::vector<Eigen::Vector3f>& static_positions,
                      const std::vector<Eigen::Vector3f>& dynamic_positions, const Eigen::Vector4f& depth_row,
                      std::vector<uint32_t>& order, SortScratch& scratch);

// The depth row of a world-to-camera matrix.
Eigen::Vector4f depth_row(const Eigen::Matrix4f& world_to_camera);

class SplatSorter {
 public:
  struct Result {
    std::vector<uint32_t> order;
    Eigen::Vector4f depth_row;
    uint64_t generation = 0;  // increases with every finished sort
    double milliseconds = 0;  // time the sort took (keys + counting sort)
  };

  // Views whose direction differs from the last sorted one by less than this cosine reuse its order.
  static constexpr float kResortCosine = 0.99999f;

  SplatSorter();
  ~SplatSorter();
  SplatSorter(const SplatSorter&) = delete;
  SplatSorter& operator=(const SplatSorter&) = delete;

  // New static positions to sort, with no dynamic ones (discards the current order).
  void set_positions(std::vector<Eigen::Vector3f> positions);
  // Replaces the dynamic positions (numbered after the static ones) and sorts again for the last
  // requested view. The current order stays available meanwhile: it may be one update behind (indices
  // past the new count included, which the caller skips) and is never dropped, so an order arrives
  // even when the positions change faster than they can be sorted.
  void set_dynamic_positions(std::vector<Eigen::Vector3f> positions);
  // Asks for the order of this view; returns at once (the worker sorts when the direction changed).
  void request(const Eigen::Matrix4f& world_to_camera);
  // The last finished order (nullptr before the first).
  std::shared_ptr<const Result> latest() const;
  // Blocks until the order for the last requested view is finished, then returns it.
  std::shared_ptr<const Result> wait() const;

 private:
  void run();

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  using Positions = std::shared_ptr<const std::vector<Eigen::Vector3f>>;
  Positions static_positions_, dynamic_positions_;
  uint64_t static_version_ = 0;  // orders of replaced static positions are dropped
  std::optional<Eigen::Vector4f> pending_;          // requested view not yet sorted
  std::optional<Eigen::Vector4f> last_requested_;   // to skip requests that change nothing
  std::shared_ptr<const Result> latest_;
  std::shared_ptr<Result> spare_;  // a former latest_ to sort into next (used by the worker thread only)
  uint64_t generation_ = 0;
  bool busy_ = false, stop_ = false;
  std::thread worker_;
};

}  // namespace lfg::render
