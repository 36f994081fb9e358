#include "recon/synth/intersect.h"

#include <algorithm>
#include <cmath>

namespace lfg::synth {

bool intersect_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min, float t_max,
                   ShapeHit& hit) {
  float t_near = -1e30f, t_far = 1e30f;
  int axis = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12f) {
      if (std::abs(o[a]) > h[a]) return false;
      continue;
    }
    const float inv = 1.0f / d[a];
    float t0 = (-h[a] - o[a]) * inv, t1 = (h[a] - o[a]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = a;
    }
    t_far = std::min(t_far, t1);
  }
  // Only entering hits count: the camera and shading points are never inside a solid.
  if (t_near > t_far || t_near <= t_min || t_near >= t_max) return false;
  hit.t = t_near;
  hit.normal = Eigen::Vector3f::Zero();
  hit.normal[axis] = d[axis] > 0 ? -1.0f : 1.0f;
  return true;
}

bool intersect_cylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min,
                        float t_max, ShapeHit& hit) {
  const float r = h.x(), half = h.z();
  bool found = false;
  float best = t_max;
  const float a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12f) {
    const float b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const float disc = b * b - a * c;
    if (disc >= 0) {
      const float t = (-b - std::sqrt(disc)) / a;  // the nearer root: the ray enters the side
      const float z = o.z() + t * d.z();
      if (t > t_min && t < best && std::abs(z) <= half) {
        best = t;
        hit.normal = Eigen::Vector3f(o.x() + t * d.x(), o.y() + t * d.y(), 0);
        found = true;
      }
    }
  }
  if (std::abs(d.z()) > 1e-12f) {
    const float cap = d.z() > 0 ? -half : half;  // the cap facing the ray
    const float t = (cap - o.z()) / d.z();
    const float x = o.x() + t * d.x(), y = o.y() + t * d.y();
    if (t > t_min && t < best && x * x + y * y <= r * r) {
      best = t;
      hit.normal = Eigen::Vector3f(0, 0, cap > 0 ? 1.0f : -1.0f);
      found = true;
    }
  }
  if (found) hit.t = best;
  return found;
}

bool intersect_ellipsoid(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h, float t_min,
                         float t_max, ShapeHit& hit) {
  const Eigen::Vector3f os = o.cwiseQuotient(h), ds = d.cwiseQuotient(h);
  const float a = ds.squaredNorm(), b = os.dot(ds), c = os.squaredNorm() - 1.0f;
  const float disc = b * b - a * c;
  if (disc < 0) return false;
  const float t = (-b - std::sqrt(disc)) / a;
  if (t <= t_min || t >= t_max) return false;
  hit.t = t;
  hit.normal = (o + t * d).cwiseQuotient(h.cwiseProduct(h));
  return true;
}

float enter_aabb(const Eigen::Vector3f& o, const Eigen::Vector3f& inv_d, const Eigen::Vector3f& lo,
                 const Eigen::Vector3f& hi, float t_min, float t_max) {
  float t_near = t_min, t_far = t_max;
  for (int a = 0; a < 3; ++a) {
    float t0 = (lo[a] - o[a]) * inv_d[a], t1 = (hi[a] - o[a]) * inv_d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return -1.0f;
  }
  return t_near;
}

}  // namespace lfg::synth
