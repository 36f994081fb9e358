#pragma once
// One predicted frame moved into the world frame by its window's similarity, with the filter's
// verdict per pixel: the working form of a frame inside fusion. Built on demand and dropped after
// use, so fusion never holds a second copy of the whole prediction.
#include <cstdint>
#include <vector>

#include "recon/fusion/filters.h"
#include "recon/fusion/sim3.h"
#include "recon/prediction.h"

namespace lfg::fusion {

struct AlignedFrame {
  const PredictedFrame* source = nullptr;
  int width = 0, height = 0;
  std::vector<float> world;     // W*H*3, world frame
  std::vector<float> depth;     // W*H, along the optical axis, world units
  std::vector<uint8_t> keep;    // W*H, 1 = passed the filters
  std::vector<uint8_t> labels;  // W*H semantic argmax; empty without semantics
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();  // rigid, world frame
  Intrinsics intrinsics;        // from the source, or fitted to its local points
  double scale = 1;             // window to world

  size_t pixels() const { return static_cast<size_t>(width) * height; }
  // Pixel of a world point in this frame (nearest pixel) and its depth; false when behind or outside.
  bool project(const Eigen::Vector3f& world_point, uint32_t& pixel, float& depth_along_axis) const;
};

// KEEP is the frame's filter verdict (filters.h; in a fusion, FilteredFrames' mask), copied in.
AlignedFrame align_frame(const PredictedFrame& frame, int width, int height, const Sim3& window_to_world,
                         const std::vector<uint8_t>& keep);

}  // namespace lfg::fusion
