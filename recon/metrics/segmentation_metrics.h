#pragma once
// Semantic segmentation scores from one accumulated confusion matrix (FCN definitions): pixel
// accuracy, mean IoU, mean Dice and frequency-weighted IoU. Classes with an empty union (absent
// from both ground truth and prediction) are left out of the means and listed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "recon/semantics.h"

namespace lfg::metrics {

struct SegmentationScores {
  bool valid = false;
  double pa = 0, miou = 0, mdice = 0, fwiou = 0;
  std::array<double, kNumClasses> iou{};       // NaN for excluded classes
  std::vector<std::string> excluded_classes;  // empty union
  int64_t pixels = 0;
};

class ConfusionMatrix {
 public:
  void add(int gt_class, int pred_class) { ++n_[gt_class][pred_class]; }
  uint64_t at(int gt_class, int pred_class) const { return n_[gt_class][pred_class]; }
  SegmentationScores scores() const;

 private:
  std::array<std::array<uint64_t, kNumClasses>, kNumClasses> n_{};
};

}  // namespace lfg::metrics
