#pragma once
// LFG's semantics scored against CamVid labels (recon/datasets/camvid.h) over six classes: road,
// vehicle, person, light-or-sign, sky, background. CamVid's SignSymbol does not say light or sign,
// so both the prediction and the label count traffic light and traffic sign as one class (reported
// under "traffic light"; "traffic sign" stays empty and out of the means). Unlabelled pixels are
// skipped.
#include <opencv2/core.hpp>

#include "recon/metrics/segmentation_metrics.h"
#include "recon/prediction.h"

namespace lfg::metrics {

class CamvidScorer {
 public:
  // `allowed`: the frame's allowed-class masks at the prediction's size (NetworkView::apply_labels
  // of camvid::read_allowed). Throws lfg::Error when the sizes differ or the frame has no semantics.
  void add(const cv::Mat& allowed, const PredictedFrame& frame, int width, int height);
  SegmentationScores scores() const { return matrix_.scores(); }
  int frames() const { return frames_; }

 private:
  ConfusionMatrix matrix_;
  int frames_ = 0;
};

}  // namespace lfg::metrics
