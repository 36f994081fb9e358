#include "recon/synth/shadows.h"

#include <algorithm>
#include <cmath>

namespace lfg::synth {
namespace {
constexpr float kCell = 4.0f;           // metres
constexpr float kHalfWidth = 48.0f;     // street frame |Y| covered: beyond the deepest building
constexpr float kSurfaceOffset = 0.02f; // start shadow rays off the surface
}  // namespace

SunShadows::SunShadows(const std::vector<PosedObject>& posed, const Vec3& sun, float x_min, float x_max)
    : posed_(posed), sun_(sun), x0_(x_min), y0_(-kHalfWidth) {
  nx_ = std::max(1, static_cast<int>(std::ceil((x_max - x_min) / kCell)));
  ny_ = static_cast<int>(std::ceil(2 * kHalfWidth / kCell));
  cells_.resize(static_cast<size_t>(nx_) * ny_);
  top_.assign(cells_.size(), -1e9f);
  for (size_t i = 0; i < posed.size(); ++i) {
    const PosedObject& p = posed[i];
    Vec3 lo = Vec3::Constant(1e9f), hi = Vec3::Constant(-1e9f);
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? p.object->bounds_max.x() : p.object->bounds_min.x(),
                        (c & 2) ? p.object->bounds_max.y() : p.object->bounds_min.y(),
                        (c & 4) ? p.object->bounds_max.z() : p.object->bounds_min.z());
      const Vec3 q = p.position + p.rotation * corner;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const int cx0 = std::max(0, static_cast<int>(std::floor((lo.x() - x0_) / kCell)));
    const int cx1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - x0_) / kCell)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((lo.y() - y0_) / kCell)));
    const int cy1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - y0_) / kCell)));
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        const size_t cell = static_cast<size_t>(cy) * nx_ + cx;
        cells_[cell].push_back(static_cast<int>(i));
        top_[cell] = std::max(top_[cell], hi.z());
      }
    top_max_ = std::max(top_max_, hi.z());
  }
}

bool SunShadows::in_shadow(const Vec3& point, const Vec3& normal) const {
  if (sun_.z() <= 0) return true;
  const Ray ray{point + kSurfaceOffset * normal, sun_};
  const float t_end = (top_max_ - ray.origin.z()) / sun_.z();  // above every object from here on
  if (t_end <= 0) return false;
  // Grid walk (Amanatides and Woo) over the cells the ray's ground track crosses.
  const float fx = (ray.origin.x() - x0_) / kCell, fy = (ray.origin.y() - y0_) / kCell;
  int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
  const float dx = sun_.x(), dy = sun_.y();
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const float delta_x = std::abs(dx) > 1e-9f ? kCell / std::abs(dx) : 1e30f;
  const float delta_y = std::abs(dy) > 1e-9f ? kCell / std::abs(dy) : 1e30f;
  float next_x = std::abs(dx) > 1e-9f ? ((dx > 0 ? cx + 1 - fx : fx - cx) * kCell) / std::abs(dx) : 1e30f;
  float next_y = std::abs(dy) > 1e-9f ? ((dy > 0 ? cy + 1 - fy : fy - cy) * kCell) / std::abs(dy) : 1e30f;
  float t = 0;
  while (t < t_end) {
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) {
      // Outside the grid the ray can only come back if it is heading back towards it.
      const bool leaving = (cx < 0 && step_x < 0) || (cx >= nx_ && step_x > 0) || (cy < 0 && step_y < 0) ||
                           (cy >= ny_ && step_y > 0);
      if (leaving) return false;
    } else {
      const size_t cell = static_cast<size_t>(cy) * nx_ + cx;
      if (ray.origin.z() + t * sun_.z() <= top_[cell]) {
        Nearest hit;
        hit.t = t_end + 1.0f;
        for (int i : cells_[cell]) {
          trace_object(posed_[i], i, ray, 0.0f, hit);
          if (hit.hit()) return true;
        }
      }
    }
    if (next_x < next_y) {
      t = next_x;
      next_x += delta_x;
      cx += step_x;
    } else {
      t = next_y;
      next_y += delta_y;
      cy += step_y;
    }
  }
  return false;
}

}  // namespace lfg::synth
