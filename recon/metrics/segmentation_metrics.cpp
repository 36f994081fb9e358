#include "recon/metrics/segmentation_metrics.h"

#include <cmath>
#include <limits>

namespace lfg::metrics {

SegmentationScores ConfusionMatrix::scores() const {
  SegmentationScores s;
  double total = 0, correct = 0;
  std::array<double, kNumClasses> gt_total{}, pred_total{};
  for (int i = 0; i < kNumClasses; ++i)
    for (int j = 0; j < kNumClasses; ++j) {
      gt_total[i] += static_cast<double>(n_[i][j]);
      pred_total[j] += static_cast<double>(n_[i][j]);
      total += static_cast<double>(n_[i][j]);
    }
  s.pixels = static_cast<int64_t>(total);
  if (total == 0) return s;
  s.valid = true;
  double iou_sum = 0, dice_sum = 0, fw = 0;
  int classes = 0;
  for (int i = 0; i < kNumClasses; ++i) {
    const double tp = static_cast<double>(n_[i][i]);
    correct += tp;
    const double uni = gt_total[i] + pred_total[i] - tp;
    if (uni == 0) {
      s.iou[i] = std::numeric_limits<double>::quiet_NaN();
      s.excluded_classes.push_back(kClassNames[i]);
      continue;
    }
    s.iou[i] = tp / uni;
    iou_sum += s.iou[i];
    dice_sum += 2 * tp / (gt_total[i] + pred_total[i]);
    fw += gt_total[i] * s.iou[i];
    ++classes;
  }
  s.pa = correct / total;
  s.miou = iou_sum / classes;
  s.mdice = dice_sum / classes;
  s.fwiou = fw / total;
  return s;
}

}  // namespace lfg::metrics
