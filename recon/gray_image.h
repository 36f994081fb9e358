#pragma once
// A frame's image (RGB8, width x height) as the 8-bit grey that point tracking and optical flow take:
// pose refinement's tracks (recon/pose), fusion's geometric motion and the motion pseudo-labels.
#include <opencv2/core.hpp>

#include "recon/prediction.h"

namespace lfg {

cv::Mat gray_image(const PredictedFrame& frame, int width, int height);

}  // namespace lfg
