#pragma once
// Network input size (no LibTorch): pi3's rule for pi3 checkpoints, LFG's fixed 518x294 for LFG
// checkpoints, or an explicit size; and the windows a clip is cut into. How a frame is cut and
// resized to that size is recon/network_view.h.
#include <vector>

#include "recon/network_view.h"

namespace lfg {

// pi3 (pi3/utils/basic.py): the first frame W0 x H0 fixes the size; scale to at most 255,000 pixels
// in multiples of 14, keeping the aspect ratio as well as the grid allows (small frames scale up).
InputSize pi3_input_size(int width, int height, int patch = 14, int pixel_limit = 255000);
// LFG's inference resolution (4d-ssl, paper supplement): 518 x 294 (a frame of another aspect is
// centre-cropped or padded to it, recon/network_view.h).
inline InputSize lfg_input_size() { return {518, 294}; }

// Windows of `observed` consecutive sampled frames, starting every `stride` frames (0 or anything
// larger than observed-1 gives observed-1: one frame of overlap); the last window is shifted back to end on the last frame so every frame is
// covered by a full window. Fewer frames than `observed` give one window of all of them.
struct Window {
  int first = 0, count = 0;  // sampled-frame range [first, first + count)
};
std::vector<Window> plan_windows(int frames, int observed, int stride = 0);

}  // namespace lfg
