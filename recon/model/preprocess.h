#pragma once
// Network input size and resizing (no LibTorch): pi3's rule for pi3 checkpoints, LFG's fixed
// 518x294 for LFG checkpoints, or an explicit size; and the windows a clip is cut into.
#include <opencv2/core.hpp>
#include <vector>

namespace lfg {

struct InputSize {
  int width = 0, height = 0;
  bool operator==(const InputSize& o) const { return width == o.width && height == o.height; }
};

// pi3 (pi3/utils/basic.py): the first frame W0 x H0 fixes the size; scale to at most 255,000 pixels
// in multiples of 14, keeping the aspect ratio as well as the grid allows (small frames scale up).
InputSize pi3_input_size(int width, int height, int patch = 14, int pixel_limit = 255000);
// LFG's inference resolution (4d-ssl, paper supplement): 518 x 294, no crop.
inline InputSize lfg_input_size() { return {518, 294}; }

// RGB 8-bit frame at `size`: returned as is when it already has the size, otherwise resized with
// INTER_AREA when shrinking both axes (anti-aliased, like PIL's LANCZOS on a downscale) and
// Lanczos-4 otherwise.
cv::Mat resize_for_network(const cv::Mat& rgb, InputSize size);

// Windows of `observed` consecutive sampled frames, starting every `stride` frames (0 or anything
// larger than observed-1 gives observed-1: one frame of overlap); the last window is shifted back to end on the last frame so every frame is
// covered by a full window. Fewer frames than `observed` give one window of all of them.
struct Window {
  int first = 0, count = 0;  // sampled-frame range [first, first + count)
};
std::vector<Window> plan_windows(int frames, int observed, int stride = 0);

}  // namespace lfg
