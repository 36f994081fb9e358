#pragma once
// Cityscapes' 19 evaluation classes (trainIds 0..18, plus 19 for the ignore label that ESPNetv2's
// Cityscapes model also predicts) and the nearest of LFG's 7 classes (recon/semantics.h), as the
// teacher's README tabulates them: what has no LFG class (sidewalk, building, vegetation, ...) is
// background; rider is a person; every wheeled class is a vehicle. Torch-free.
#include <cstdint>
#include <opencv2/core.hpp>

#include "recon/semantics.h"

namespace lfg {

inline constexpr int kCityscapesClasses = 20;

// trainId -> LFG class; an id outside 0..19 is background.
SemanticClass cityscapes_to_lfg(int train_id);

// The LFG class map of channel-major logits [20, height, width]: the argmax over the 20 trainIds
// (the first on a tie), then cityscapes_to_lfg. Returns CV_8U, height x width.
cv::Mat lfg_class_map(const float* logits, int width, int height);

}  // namespace lfg
