#pragma once
// Sun shadows: the posed objects in a uniform grid over the street plane, walked cell by cell along
// a ray towards the sun. A cell is skipped when the ray already passes above everything in it, so
// rays from the road clear the cars in a few metres and only meet buildings and trees.
#include <vector>

#include "recon/synth/ray_cast.h"

namespace lfg::synth {

class SunShadows {
 public:
  // Covers the street for X in [x_min, x_max]; objects elsewhere cast no shadow.
  SunShadows(const std::vector<PosedObject>& posed, const Vec3& sun, float x_min, float x_max);
  // Whether a surface point (street frame) with outward normal n is hidden from the sun.
  bool in_shadow(const Vec3& point, const Vec3& normal) const;

 private:
  const std::vector<PosedObject>& posed_;
  Vec3 sun_;
  float x0_, y0_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;  // object indices per cell, in object order
  std::vector<float> top_;               // highest object point per cell
  float top_max_ = 0;
};

}  // namespace lfg::synth
