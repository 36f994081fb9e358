#pragma once
// The depth of a vehicle or person from the road it stands on. A small model's depth of a car is
// often wrong (a car alongside at the camera's speed, whose image stands still, then looks like a far
// static thing), but the road plane (ground_height.h) is fitted to thousands of pixels: where a
// column of the object's region ends on road, the ray through the bottom edge of its lowest pixel
// meets the plane at the object's foot, and the column above it stands upright at that depth (the
// stixel model of driving scenes). Columns whose lowest pixel has no road under it (hidden by
// another object, cut by the image edge) take the depth of the nearest column that has.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "recon/prediction.h"

namespace lfg::fusion {

// The road in a camera's frame, world units: normal . X + height = 0, normal unit, towards the camera.
struct RoadPlane {
  Eigen::Vector3f normal{0, -1, 0};
  float height = 0;
  bool valid() const { return height > 0; }
};

// Depth along the optical axis where the ray through (U, V) meets the plane; 0 when it does not (at
// or above the horizon).
float plane_depth(const RoadPlane& plane, const Intrinsics& k, float u, float v);

// One object region's depth from its contact with the road, per pixel of PIXELS (row-major indices
// into a WIDTH x HEIGHT frame; LABELS: its semantic classes). Returns how many of the region's
// columns touch the road (0: DEPTH is left as it is).
int road_contact_depth(const std::vector<uint32_t>& pixels, int width, int height, const uint8_t* labels,
                       const RoadPlane& plane, const Intrinsics& k, std::vector<float>& depth);

}  // namespace lfg::fusion
