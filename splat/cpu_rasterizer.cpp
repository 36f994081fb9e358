#include "splat/cpu_rasterizer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace lfg::splat {

Eigen::Matrix3f covariance(const Gaussian& g) {
  const Eigen::Matrix3f rs = g.rotation.normalized().toRotationMatrix() * g.scale.asDiagonal();
  return rs * rs.transpose();
}

std::optional<ProjectedSplat> project(const Gaussian& g, const PinholeView& view) {
  const Eigen::Matrix3f w = view.world_to_camera.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = w * g.position + view.world_to_camera.topRightCorner<3, 1>();
  if (t.z() <= view.near_plane) return std::nullopt;
  // The Jacobian is evaluated at a point clamped to 1.3x the field of view, so splats far off-screen do
  // not explode into huge quads.
  const float lim_x = 1.3f * 0.5f * view.width / view.fx, lim_y = 1.3f * 0.5f * view.height / view.fy;
  const float tx = std::clamp(t.x() / t.z(), -lim_x, lim_x) * t.z();
  const float ty = std::clamp(t.y() / t.z(), -lim_y, lim_y) * t.z();
  Eigen::Matrix<float, 2, 3> j;
  j << view.fx / t.z(), 0, -view.fx * tx / (t.z() * t.z()), 0, view.fy / t.z(), -view.fy * ty / (t.z() * t.z());
  const Eigen::Matrix<float, 2, 3> jw = j * w;
  const Eigen::Matrix2f cov = jw * covariance(g) * jw.transpose();
  const float a = cov(0, 0) + kSplatLowPass, b = cov(0, 1), c = cov(1, 1) + kSplatLowPass;
  const float det = a * c - b * b;
  if (!(det > 0)) return std::nullopt;
  const float mid = 0.5f * (a + c);
  const float rad = std::sqrt(std::max(0.1f, mid * mid - det));
  const float l1 = mid + rad, l2 = mid - rad;
  if (!(l2 > 0)) return std::nullopt;
  const Eigen::Vector2f v1 = (a >= c ? Eigen::Vector2f(l1 - c, b) : Eigen::Vector2f(b, l1 - a)).normalized();
  const Eigen::Vector2f v2(-v1.y(), v1.x());
  ProjectedSplat s;
  s.center = {view.fx * t.x() / t.z() + view.cx, view.fy * t.y() / t.z() + view.cy};
  s.conic = {c / det, -b / det, a / det};
  s.axis1 = v1 * std::min(kSplatExtentSigmas * std::sqrt(l1), kSplatMaxAxis);
  s.axis2 = v2 * std::min(kSplatExtentSigmas * std::sqrt(l2), kSplatMaxAxis);
  s.depth = t.z();
  s.opacity = g.opacity;
  s.color = g.color;
  return s;
}

float splat_alpha(const ProjectedSplat& s, float x, float y) {
  const Eigen::Vector2f d(x - s.center.x(), y - s.center.y());
  // Outside the (possibly capped) quad nothing is drawn, as in GL.
  if (std::abs(d.dot(s.axis1)) > s.axis1.squaredNorm() || std::abs(d.dot(s.axis2)) > s.axis2.squaredNorm()) return 0;
  const float r2 = s.conic.x() * d.x() * d.x() + 2 * s.conic.y() * d.x() * d.y() + s.conic.z() * d.y() * d.y();
  if (r2 > kSplatMaxR2) return 0;
  const float alpha = std::min(0.99f, s.opacity * std::exp(-0.5f * r2));
  return alpha < 1.0f / 255 ? 0 : alpha;
}

cv::Mat rasterize(const std::vector<Gaussian>& gaussians, const PinholeView& view, const Eigen::Vector4f& background) {
  std::vector<ProjectedSplat> splats;
  for (const auto& g : gaussians)
    if (auto s = project(g, view)) splats.push_back(*s);
  std::stable_sort(splats.begin(), splats.end(), [](const auto& x, const auto& y) { return x.depth > y.depth; });
  cv::Mat out(view.height, view.width, CV_32FC4, cv::Scalar(background[0], background[1], background[2], background[3]));
  for (const auto& s : splats) {
    const float ex = std::abs(s.axis1.x()) + std::abs(s.axis2.x()), ey = std::abs(s.axis1.y()) + std::abs(s.axis2.y());
    const int x0 = std::max(0, static_cast<int>(std::floor(s.center.x() - ex)));
    const int x1 = std::min(view.width - 1, static_cast<int>(std::ceil(s.center.x() + ex)));
    const int y0 = std::max(0, static_cast<int>(std::floor(s.center.y() - ey)));
    const int y1 = std::min(view.height - 1, static_cast<int>(std::ceil(s.center.y() + ey)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float alpha = splat_alpha(s, static_cast<float>(x), static_cast<float>(y));
        if (alpha == 0) continue;
        cv::Vec4f& px = out.at<cv::Vec4f>(y, x);
        for (int k = 0; k < 3; ++k) px[k] = alpha * s.color[k] + (1 - alpha) * px[k];
        px[3] = alpha + (1 - alpha) * px[3];
      }
  }
  return out;
}

}  // namespace lfg::splat
