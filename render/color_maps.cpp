#include "render/color_maps.h"

#include <algorithm>
#include <cmath>

#include "recon/semantics.h"

namespace lfg::render {
namespace {

// Piecewise-linear interpolation through evenly spaced control colours.
template <size_t N>
Rgb8 ramp(const std::array<Rgb8, N>& stops, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * (N - 1);
  const size_t i = std::min(static_cast<size_t>(t), N - 2);
  const float f = t - i;
  Rgb8 out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::lround(stops[i][c] * (1 - f) + stops[i + 1][c] * f));
  return out;
}

}  // namespace

Rgb8 turbo(float t) {
  static constexpr std::array<Rgb8, 7> stops = {{{48, 18, 59}, {70, 131, 248}, {27, 208, 213}, {97, 252, 108},
                                                 {210, 233, 53}, {254, 155, 45}, {122, 4, 3}}};
  return ramp(stops, t);
}

Rgb8 magma(float t) {
  static constexpr std::array<Rgb8, 5> stops = {{{0, 0, 4}, {81, 18, 124}, {183, 55, 121}, {252, 137, 97}, {252, 253, 191}}};
  return ramp(stops, t);
}

Rgb8 class_color(int class_id) {
  if (class_id < 0 || class_id >= kNumClasses) return {128, 128, 128};
  return kClassColors[class_id];
}

}  // namespace lfg::render
