#include "recon/model/preprocess.h"

#include <algorithm>
#include <cmath>

namespace lfg {

InputSize pi3_input_size(int width, int height, int patch, int pixel_limit) {
  const double scale = std::sqrt(static_cast<double>(pixel_limit) / (static_cast<double>(width) * height));
  // Python's round() (half to even) on the patch counts.
  auto py_round = [](double x) { return static_cast<int>(std::nearbyint(x)); };
  int k = py_round(width * scale / patch), m = py_round(height * scale / patch);
  const double aspect = static_cast<double>(width) / height;
  while (static_cast<long>(k) * patch * m * patch > pixel_limit) {
    if (static_cast<double>(k) / m > aspect) --k;
    else --m;
  }
  return {patch * std::max(1, k), patch * std::max(1, m)};
}

std::vector<Window> plan_windows(int frames, int observed, int stride) {
  std::vector<Window> windows;
  if (frames <= 0 || observed <= 0) return windows;
  if (frames <= observed) return {{0, frames}};
  const int max_stride = std::max(1, observed - 1);  // consecutive windows share at least one frame
  stride = stride <= 0 ? max_stride : std::min(stride, max_stride);
  for (int first = 0;; first += stride) {
    if (first + observed >= frames) {
      windows.push_back({frames - observed, observed});
      break;
    }
    windows.push_back({first, observed});
  }
  return windows;
}

}  // namespace lfg
