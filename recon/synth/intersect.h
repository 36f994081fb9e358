#pragma once
// Ray intersections with the world's analytic shapes, each in its own canonical frame (box centred
// at the origin with half extents h; cylinder along z, radius h.x, half length h.z; ellipsoid with
// radii h). Rays are o + t d with d of any length; a hit needs t in (t_min, t_max).
#include <Eigen/Core>

namespace lfg::synth {

struct ShapeHit {
  float t;
  Eigen::Vector3f normal;  // outward, canonical frame, not normalised
};

bool intersect_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min, float t_max,
                   ShapeHit& hit);
bool intersect_cylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min,
                        float t_max, ShapeHit& hit);
bool intersect_ellipsoid(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min,
                         float t_max, ShapeHit& hit);

// Entry distance of the ray into an axis-aligned box [lo, hi] (t_min when it starts inside), or a
// negative value when the ray misses it within (t_min, t_max).
float enter_aabb(const Eigen::Vector3f& o, const Eigen::Vector3f& inv_d, const Eigen::Vector3f& lo,
                 const Eigen::Vector3f& hi, float t_min, float t_max);

}  // namespace lfg::synth
