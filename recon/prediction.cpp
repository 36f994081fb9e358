#include "recon/prediction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "recon/semantics.h"

namespace lfg {

Eigen::Matrix3f Intrinsics::matrix() const {
  Eigen::Matrix3f k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

uint8_t PredictedFrame::label(size_t pixel) const {
  const float* p = &semantics[pixel * kNumClasses];
  return static_cast<uint8_t>(std::max_element(p, p + kNumClasses) - p);
}

int Prediction::num_windows() const {
  int n = 0;
  for (const auto& f : frames) n = std::max(n, f.window + 1);
  return n;
}

std::vector<const PredictedFrame*> Prediction::window_frames(int window) const {
  std::vector<const PredictedFrame*> out;
  for (const auto& f : frames)
    if (f.window == window) out.push_back(&f);
  return out;
}

void update_world_points(PredictedFrame& frame) {
  const Eigen::Matrix3f r = frame.cam_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = frame.cam_to_world.topRightCorner<3, 1>();
  frame.world_points.resize(frame.local_points.size());
  const size_t n = frame.local_points.size() / 3;
  Eigen::Map<const Eigen::Matrix3Xf> local(frame.local_points.data(), 3, n);
  Eigen::Map<Eigen::Matrix3Xf> world(frame.world_points.data(), 3, n);
  world = (r * local).colwise() + t;
}

Intrinsics fit_intrinsics(const std::vector<float>& local_points, int width, int height) {
  // Two independent 2-parameter least-squares fits: u = fx * (X/Z) + cx and v = fy * (Y/Z) + cy.
  double sa = 0, saa = 0, su = 0, sau = 0, sb = 0, sbb = 0, sv = 0, sbv = 0;
  size_t n = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float* p = &local_points[(static_cast<size_t>(y) * width + x) * 3];
      if (!(p[2] > 1e-6f) || !std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
      const double a = p[0] / p[2], b = p[1] / p[2];
      sa += a; saa += a * a; su += x; sau += a * x;
      sb += b; sbb += b * b; sv += y; sbv += b * y;
      ++n;
    }
  Intrinsics k;
  if (n < 3) return k;
  const double da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (std::abs(da) < 1e-12 || std::abs(db) < 1e-12) return k;
  k.fx = static_cast<float>((n * sau - sa * su) / da);
  k.cx = static_cast<float>((su - k.fx * sa) / n);
  k.fy = static_cast<float>((n * sbv - sb * sv) / db);
  k.cy = static_cast<float>((sv - k.fy * sb) / n);
  return k;
}

}  // namespace lfg
