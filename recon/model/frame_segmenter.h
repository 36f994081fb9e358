#pragma once
// What gives a frame's semantics when the model's own are not wanted: a segmenter answering LFG's 7
// class probabilities per pixel. The pipeline's predict stage asks it for every observed frame
// (`--semantics teacher`; future frames keep the model's). The street segmenter (ESPNetv2 on
// Cityscapes, recon/model/street_segmenter.h) and `teach`'s TorchScript segmenter
// (recon/model/segmenter.h) implement it. Header only and torch-free, like window_predictor.h.
#include <opencv2/core.hpp>
#include <vector>

#include "recon/network_view.h"

namespace lfg {

class FrameSegmenter {
 public:
  virtual ~FrameSegmenter() = default;
  // The size frames should come at (the pipeline cuts the network's view of the source frame to it);
  // 0x0: the prediction's own frame images, as they are.
  virtual InputSize input_size() const = 0;
  // H*W*7 class probabilities (pixel-major, LFG's class order: recon/semantics.h) of an 8-bit RGB frame
  // of any size, at width x height. Throws lfg::Error naming the segmenter's file.
  virtual std::vector<float> probabilities(const cv::Mat& rgb, int width, int height) = 0;
};

}  // namespace lfg
