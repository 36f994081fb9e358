#pragma once
// The CPU reference splat rasteriser: the oracle for the GL renderer, written for clarity, not speed.
// Same maths as shaders/splats.*.glsl (formats.md section 9): EWA projection with the Jacobian's
// +-1.3 tan(fov/2) clamp, +0.3 px^2 low-pass, quad of k = 2 sqrt(2) standard deviations with semi-axes
// capped at 1024 px, alpha = min(0.99, o exp(-r^2/2)) skipped below 1/255 and beyond r^2 > 8, and
// premultiplied "over" blending far to near (exact float depth order, ties in input order).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// A pinhole view in OpenCV axes; pixel centres at integer coordinates.
struct PinholeView {
  Eigen::Matrix4f world_to_camera = Eigen::Matrix4f::Identity();
  float fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  float near_plane = 0.05f;
};

inline constexpr float kSplatLowPass = 0.3f;        // px^2 added to both diagonal entries
inline constexpr float kSplatExtentSigmas = 2.8284271f;  // quad half-size in standard deviations
inline constexpr float kSplatMaxAxis = 1024.0f;     // px cap of each semi-axis
inline constexpr float kSplatMaxR2 = 8.0f;          // Mahalanobis r^2 beyond which nothing is drawn

// World covariance R S S^T R^T of a Gaussian.
Eigen::Matrix3f covariance(const Gaussian& g);

struct ProjectedSplat {
  Eigen::Vector2f center;        // pixel
  Eigen::Vector3f conic;         // inverse 2D covariance (a, b, c) of [[a, b], [b, c]]
  Eigen::Vector2f axis1, axis2;  // quad semi-axis vectors in pixels (capped)
  float depth = 0;               // camera z
  float opacity = 0;
  Eigen::Vector3f color;
};
// nullopt when the splat is behind the near plane or degenerate.
std::optional<ProjectedSplat> project(const Gaussian& g, const PinholeView& view);

// Alpha of a projected splat at pixel (x, y), 0 where nothing is drawn.
float splat_alpha(const ProjectedSplat& s, float x, float y);

// Renders to CV_32FC4: premultiplied RGB and coverage alpha in [0,1], over a background of premultiplied
// RGBA BACKGROUND (rows top to bottom).
cv::Mat rasterize(const std::vector<Gaussian>& gaussians, const PinholeView& view,
                  const Eigen::Vector4f& background = Eigen::Vector4f::Zero());

}  // namespace lfg::splat
