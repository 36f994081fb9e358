#pragma once
// An optional semantic teacher for `lfg4d teach`: any segmentation network the user exports to
// TorchScript (torch.jit.script or torch.jit.trace, then .save), loaded with torch::jit::load.
//
// The contract, so any model can be wrapped to it in a few lines of Python:
//   input   one frame, float32 [1, 3, H, W], RGB in [0, 1] (no mean/std normalisation: the wrapper
//           applies its network's own), at the teacher's network size;
//   output  float [1, 7, h, w] logits in LFG's class order (recon/semantics.h: road, vehicle,
//           person, traffic light, traffic sign, sky, background); h x w may be smaller (SegFormer
//           predicts at a quarter of the input) and is resized bilinearly to H x W.
// The teacher files then hold the softmax of the logits as the frames' soft semantic targets.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "recon/model/frame_segmenter.h"

namespace lfg {

class Segmenter final : public FrameSegmenter {
 public:
  // Throws lfg::Error naming the file when it is not a TorchScript module.
  static Segmenter load(const std::filesystem::path& path);

  // Any size: the script takes the prediction's frame images as they are.
  InputSize input_size() const override { return {}; }
  // H*W*7 class probabilities of an RGB8 image, its logits resized to width x height. Throws
  // lfg::Error naming the module when its output breaks the contract above.
  std::vector<float> probabilities(const cv::Mat& rgb, int width, int height) override;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace lfg
