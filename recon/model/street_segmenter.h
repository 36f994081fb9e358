#pragma once
// Torch-free API of the street-scene segmenter (`lfg4d segment`, and the teacher of LFG's semantics):
// ESPNetv2 trained on Cityscapes by its authors (recon/model/espnetv2.h; weights bundled as
// assets/teachers/espnetv2-s2.0-cityscapes.safetensors, recon/bundled_model.h). LibTorch stays in
// recon/model/*.cpp.
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/model/cityscapes_classes.h"
#include "recon/model/frame_segmenter.h"
#include "recon/network_view.h"
#include "recon/npz.h"

namespace lfg {

// One frame's result.
struct StreetSegmentation {
  int width = 0, height = 0;  // the network input the frame was resized to
  std::vector<float> logits;  // [20, height, width] raw Cityscapes-trainId logits, channel-major
  cv::Mat classes;            // CV_8U at the frame's own size: LFG class ids (lfg_class_map)
};

// The teacher's input size in the pipeline (`--semantics teacher`): near the student's 16:9 view, in
// multiples of 16; 68-75 ms a frame on one core, 47 ms on two (docs/segment.md).
inline constexpr InputSize kStreetTeacherSize{448, 256};

class StreetSegmenter final : public FrameSegmenter {
 public:
  // Reads the authors' state_dict strictly (every key used, shapes checked); throws lfg::Error
  // naming the file.
  static StreetSegmenter load(const std::filesystem::path& path);
  StreetSegmenter(StreetSegmenter&&) noexcept;
  StreetSegmenter& operator=(StreetSegmenter&&) noexcept;
  ~StreetSegmenter();

  const std::string& path() const;

  // FrameSegmenter: frames at kStreetTeacherSize; the softmax of the 20 trainIds' logits summed into
  // LFG's 7 classes (cityscapes_to_lfg), resized bilinearly to width x height.
  InputSize input_size() const override { return kStreetTeacherSize; }
  std::vector<float> probabilities(const cv::Mat& rgb, int width, int height) override;

  // An 8-bit RGB frame of any size: the whole frame resized to `size` (resize_for_network; both
  // multiples of 16, else lfg::Error), the network's logits there, and the class map of those logits
  // resized bilinearly back to the frame (pixel centres aligned, as cv::resize).
  StreetSegmentation segment(const cv::Mat& rgb, InputSize size) const;

  // The raw forward for parity with the reference: images float32 [B, 3, H, W], RGB in [0, 1] before
  // ImageNet normalisation, H and W multiples of 16 -> "logits" [B, 20, H, W] and the encoder's
  // "level1" .. "level4" (/2, /4, /8, /16; 32, 128, 256, 512 channels). Throws lfg::Error on
  // another shape.
  std::map<std::string, NpyArray> run_arrays(const NpyArray& images) const;

 private:
  struct Impl;
  explicit StreetSegmenter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Throws lfg::Error (naming `what`) unless width and height are positive multiples of 16, the sizes
// ESPNetv2's four stride-2 levels take.
void check_segmenter_size(InputSize size, const std::string& what);

}  // namespace lfg
