#include "recon/fusion/aligned_frame.h"

#include <cmath>

namespace lfg::fusion {

bool AlignedFrame::project(const Eigen::Vector3f& p, uint32_t& pixel, float& z) const {
  const Eigen::Matrix3f r = cam_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3f l = r.transpose() * (p - cam_to_world.topRightCorner<3, 1>());
  if (!(l.z() > 0)) return false;
  const float u = intrinsics.fx * l.x() / l.z() + intrinsics.cx, v = intrinsics.fy * l.y() / l.z() + intrinsics.cy;
  const long x = std::lround(u), y = std::lround(v);
  if (x < 0 || y < 0 || x >= width || y >= height) return false;
  pixel = static_cast<uint32_t>(y * width + x);
  z = l.z();
  return true;
}

AlignedFrame align_frame(const PredictedFrame& f, int width, int height, const Sim3& s, const std::vector<uint8_t>& keep) {
  AlignedFrame a;
  a.source = &f;
  a.width = width;
  a.height = height;
  a.scale = s.scale;
  const size_t n = a.pixels();
  a.keep = keep;
  a.world.resize(3 * n);
  a.depth.resize(n);
  const Eigen::Matrix3f m = (s.scale * s.rotation).cast<float>();
  const Eigen::Vector3f t = s.translation.cast<float>();
  const float sc = static_cast<float>(s.scale);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Vector3f> w(&f.world_points[3 * i]);
    Eigen::Map<Eigen::Vector3f>(&a.world[3 * i]) = m * w + t;
    a.depth[i] = sc * f.local_points[3 * i + 2];
  }
  if (f.has_semantics()) {
    a.labels.resize(n);
    for (size_t i = 0; i < n; ++i) a.labels[i] = f.label(i);
  }
  a.cam_to_world = s.apply_to_pose(f.cam_to_world);
  a.intrinsics = f.intrinsics.valid() ? f.intrinsics : fit_intrinsics(f.local_points, width, height);
  return a;
}

}  // namespace lfg::fusion
