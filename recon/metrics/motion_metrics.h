#pragma once
// Motion-mask IoU: a pixel is moving when its probability exceeds 0.5. Reported pooled over all
// pixels of the evaluated frames (dataset-level IoU) and as the mean of per-frame IoU (region
// similarity J, 1 for a frame where both masks are empty).
#include <cstdint>

namespace lfg::metrics {

inline constexpr float kMotionThreshold = 0.5f;

struct MotionScores {
  bool valid = false;
  double iou = 0, mean_frame_iou = 0;
  int64_t pixels = 0;
  int frames = 0;
};

class MotionAccumulator {
 public:
  void add_frame(const float* pred, const float* gt, int64_t pixels);
  MotionScores scores() const;

 private:
  int64_t intersection_ = 0, union_ = 0, pixels_ = 0;
  double frame_iou_sum_ = 0;
  int frames_ = 0;
};

}  // namespace lfg::metrics
