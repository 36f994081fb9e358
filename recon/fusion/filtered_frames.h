#pragma once
// Fusion's per-pixel filter (filters.h) applied to each frame of a prediction once, however many steps
// of one fusion ask for it: the window chain (its overlaps and road planes), the geometric motion
// check, the scene's voxel size and the voxel fusion all read the same masks. A mask is made on first
// use, or for every frame at once by filter_all (in parallel), and kept until the fusion ends (one
// byte per pixel of each frame).
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "recon/fusion/filters.h"
#include "recon/prediction.h"

namespace lfg::fusion {

class FilteredFrames {
 public:
  // PREDICTION must outlive this object and keep its frames where they are.
  FilteredFrames(const Prediction& prediction, const FilterOptions& options);

  // Filters every observed frame, and the predicted ones too with WITH_FUTURE, on all cores.
  void filter_all(bool with_future);

  // FRAME's mask (W*H, 1 = usable); FRAME is one of the prediction's frames. Any thread may ask: each
  // frame is filtered once, by whichever asks first.
  const std::vector<uint8_t>& keep(const PredictedFrame& frame);
  // How many of FRAME's pixels each rule dropped.
  const FilterCounts& counts(const PredictedFrame& frame);
  // Frames filtered so far (each once), and how often a step asked for a mask: what filtering on every
  // request would have cost.
  int filtered() const { return filtered_.load(); }
  int requests() const { return requests_.load(); }

 private:
  size_t index_of(const PredictedFrame& frame) const;
  void ensure(size_t index);

  const Prediction& prediction_;
  FilterOptions options_;
  std::vector<std::vector<uint8_t>> keep_;
  std::vector<FilterCounts> counts_;
  std::unique_ptr<std::once_flag[]> done_;
  std::atomic<int> filtered_{0}, requests_{0};
};

}  // namespace lfg::fusion
