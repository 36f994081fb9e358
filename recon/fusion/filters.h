#pragma once
// Per-pixel filters applied before fusion: which pixels of a predicted frame are trustworthy
// geometry. Each rejected pixel is counted under the first rule that rejects it, so a user sees
// why points went missing (non-finite values, low confidence, sky, flying pixels at edges).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "recon/prediction.h"

namespace lfg::fusion {

struct FilterOptions {
  // Absolute probability; pixels below are dropped. 0.2: on the real clips' held-out frames (`lfg4d
  // eval --photometric`) the pixels the bundled model gives under 0.2 draw worse than a flat colour
  // would (+1.3 dB on kitti-seq1, +2.2 dB on the highway against 0.1); higher thresholds gain more on
  // kitti-seq1 but lengthen its fused path past 3 % (docs/fusion-and-outputs.md).
  float min_confidence = 0.2f;
  float confidence_percentile = 0;   // 0..100: also drop this lowest share of each frame's confidences
  bool remove_sky = true;            // drop pixels whose semantic argmax is sky (needs semantics)
  // Flying pixels at depth discontinuities: |d(x-1) + d(x+1) - 2 d(x)| > rtol * d(x) along x or y (the
  // second difference, so a smooth slope such as a far road is kept while both sides of a jump go).
  float depth_edge_rtol = 0.05f;     // 0 disables
  // Normal discontinuities: angle between a pixel's normal and a 4-neighbour's above this. 0 disables
  // (off by default: it also trims real corners and noisy predicted surfaces).
  float normal_edge_degrees = 0;
};

struct FilterCounts {
  size_t total = 0, non_finite = 0, behind_camera = 0, low_confidence = 0, sky = 0, depth_edge = 0,
         normal_edge = 0, kept = 0;
  FilterCounts& operator+=(const FilterCounts& o);
  std::string summary() const;  // "kept K of N (non-finite a, behind camera b, ...)"
};

// Fills keep (W*H, 1 = usable) for one frame and adds the per-rule counts to `counts`.
void filter_frame(const PredictedFrame& frame, int width, int height, const FilterOptions& options,
                  std::vector<uint8_t>& keep, FilterCounts& counts);

}  // namespace lfg::fusion
