#pragma once
// A scene of 3D Gaussians: static ones in the world frame and dynamic ones that belong to a moving
// object with a rigid pose per frame, so the scene can be placed at any time t.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace lfg::splat {

struct Gaussian {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f scale = Eigen::Vector3f::Constant(0.01f);  // standard deviations (linear, not log)
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  float opacity = 1;                                          // [0,1] (not a logit)
  Eigen::Vector3f color = Eigen::Vector3f::Constant(0.5f);    // RGB [0,1]; SH DC = (color - 0.5) / C0
  uint8_t label = 6;                                          // semantic class
  float confidence = 1;
};

// 0th-order spherical harmonic constant used by 3DGS to map colour to the DC coefficient.
inline constexpr float kShC0 = 0.28209479177387814f;

struct DynamicObject {
  int instance = 0;
  uint8_t label = 1;
  std::vector<Gaussian> gaussians;               // object frame
  std::vector<double> times;                     // increasing
  std::vector<Eigen::Matrix4f> object_to_world;  // rigid, one per time
  std::vector<bool> is_future;

  bool visible_at(double t) const;       // t within [times.front(), times.back()]
  // Pose at t: slerp of rotation and lerp of translation between the bracketing keys.
  Eigen::Matrix4f pose_at(double t) const;
};

struct GaussianScene {
  std::vector<Gaussian> static_gaussians;
  std::vector<DynamicObject> objects;

  size_t dynamic_count() const;
  // Static Gaussians plus every object visible at t, placed with its pose at t.
  std::vector<Gaussian> at_time(double t) const;
  // Only the objects visible at t, placed with their poses at t.
  std::vector<Gaussian> dynamic_at_time(double t) const;
};

// Applies a rigid transform to a Gaussian (position and orientation).
Gaussian transformed(const Gaussian& g, const Eigen::Matrix4f& rigid);

// The fused world's OpenCV axes (right, down, forward) turned 180 degrees about x into right, up,
// back: glTF's y-up axes, as scene.glb has them. The turn is its own inverse.
inline Eigen::Matrix4f opencv_to_right_up_back() { return Eigen::Vector4f(1, -1, -1, 1).asDiagonal(); }

}  // namespace lfg::splat
