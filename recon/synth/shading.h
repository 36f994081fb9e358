#pragma once
// Procedural materials and lighting of the synthetic world: what colour a hit surface has.
#include <Eigen/Core>

#include "recon/synth/street.h"

namespace lfg::synth {

struct SurfacePoint {
  Material material = Material::Asphalt;
  const Part* part = nullptr;       // null for the ground
  Eigen::Vector3f local{0, 0, 0};   // part frame (ground: street frame), texture coordinates
  Eigen::Vector3f local_normal{0, 0, 1};
  Eigen::Vector3f street{0, 0, 0};  // street frame position
  Eigen::Vector3f normal{0, 0, 1};  // street frame, unit
  Eigen::Vector3f view{1, 0, 0};    // unit ray direction, street frame
  float distance = 0;               // metres from the camera
  float footprint = 0.01f;          // metres per pixel at the hit
  bool sunlit = true;               // faces the sun and nothing is in between
};

// Linear RGB of a surface point under the street's sun and sky, with distance haze.
Eigen::Vector3f shade_surface(const Street& street, const SurfacePoint& s);
// Linear RGB of the sky in a (unit, street frame) direction.
Eigen::Vector3f shade_sky(const Street& street, const Eigen::Vector3f& direction);

// Linear [0,1] to 8-bit sRGB-like (gamma 2.2).
unsigned char encode_srgb(float linear);

}  // namespace lfg::synth
