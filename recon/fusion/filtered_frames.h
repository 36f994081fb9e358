#pragma once
// Fusion's per-pixel filter (filters.h) applied to each frame of a prediction once, however many steps
// of one fusion ask for it: the window chain (its overlaps and road planes), the geometric motion
// check, the scene's voxel size and the voxel fusion all read the same masks. A mask is made on first
// use and kept until the fusion ends (one byte per pixel of each frame asked for).
#include <cstdint>
#include <vector>

#include "recon/fusion/filters.h"
#include "recon/prediction.h"

namespace lfg::fusion {

class FilteredFrames {
 public:
  // PREDICTION must outlive this object and keep its frames where they are.
  FilteredFrames(const Prediction& prediction, const FilterOptions& options);

  // FRAME's mask (W*H, 1 = usable); FRAME is one of the prediction's frames.
  const std::vector<uint8_t>& keep(const PredictedFrame& frame);
  // How many of FRAME's pixels each rule dropped.
  const FilterCounts& counts(const PredictedFrame& frame);
  // How many frames were filtered so far (each once).
  int filtered() const { return filtered_; }

 private:
  size_t index_of(const PredictedFrame& frame) const;
  void ensure(size_t index);

  const Prediction& prediction_;
  FilterOptions options_;
  std::vector<std::vector<uint8_t>> keep_;
  std::vector<FilterCounts> counts_;
  std::vector<uint8_t> done_;
  int filtered_ = 0;
};

}  // namespace lfg::fusion
