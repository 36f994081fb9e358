#include "recon/metrics/motion_metrics.h"

namespace lfg::metrics {

void MotionAccumulator::add_frame(const float* pred, const float* gt, int64_t pixels) {
  int64_t inter = 0, uni = 0;
  for (int64_t i = 0; i < pixels; ++i) {
    const bool p = pred[i] > kMotionThreshold, g = gt[i] > kMotionThreshold;
    inter += p && g;
    uni += p || g;
  }
  intersection_ += inter;
  union_ += uni;
  pixels_ += pixels;
  frame_iou_sum_ += uni == 0 ? 1.0 : static_cast<double>(inter) / static_cast<double>(uni);
  ++frames_;
}

MotionScores MotionAccumulator::scores() const {
  MotionScores s;
  s.pixels = pixels_;
  s.frames = frames_;
  if (frames_ == 0) return s;
  s.valid = true;
  s.iou = union_ == 0 ? 1.0 : static_cast<double>(intersection_) / static_cast<double>(union_);
  s.mean_frame_iou = frame_iou_sum_ / frames_;
  return s;
}

}  // namespace lfg::metrics
