#include "recon/synth/noise.h"

#include <algorithm>
#include <cmath>

#include "recon/synth/random.h"

namespace lfg::synth {

namespace {
inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }
inline float lerp(float a, float b, float t) { return a + (b - a) * t; }
}  // namespace

float value_noise(const Eigen::Vector3f& p, uint32_t seed) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int32_t x = static_cast<int32_t>(fx), y = static_cast<int32_t>(fy), z = static_cast<int32_t>(fz);
  const float tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  auto h = [&](int dx, int dy, int dz) { return lattice_hash(x + dx, y + dy, z + dz, seed); };
  const float x00 = lerp(h(0, 0, 0), h(1, 0, 0), tx), x10 = lerp(h(0, 1, 0), h(1, 1, 0), tx);
  if (tz == 0) return lerp(x00, x10, ty);  // on a lattice plane (the flat ground): half the work
  const float x01 = lerp(h(0, 0, 1), h(1, 0, 1), tx), x11 = lerp(h(0, 1, 1), h(1, 1, 1), tx);
  return lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz);
}

float fractal_noise(const Eigen::Vector3f& p, float wavelength, int octaves, float footprint, uint32_t seed) {
  float sum = 0, weight = 0, amplitude = 1;
  for (int o = 0; o < octaves; ++o) {
    // 1 when the octave spans 4+ pixels, 0 below 2 pixels: blends towards the mean (0.5).
    const float visibility = std::clamp(wavelength / std::max(footprint, 1e-6f) * 0.5f - 1.0f, 0.0f, 1.0f);
    const float n = visibility > 0 ? value_noise(p / wavelength, seed + 1013u * static_cast<uint32_t>(o)) : 0.5f;
    sum += amplitude * (0.5f + (n - 0.5f) * visibility);
    weight += amplitude;
    amplitude *= 0.55f;
    wavelength *= 0.5f;
  }
  return sum / weight;
}

}  // namespace lfg::synth
