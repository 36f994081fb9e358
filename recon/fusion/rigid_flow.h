#pragma once
// The flow the static world makes between two cameras: a pixel at a known depth lifted into 3D in the
// first camera and seen from the second. Where the observed flow (dense_flow.h) departs from it, the
// thing seen there moved (or its depth is wrong: road_contact_depth.h).
#include <Eigen/Core>

#include "recon/fusion/aligned_frame.h"

namespace lfg::fusion {

class RigidFlow {
 public:
  // FROM and TO: the two frames' cameras in the world frame (fusion's, after chaining).
  RigidFlow(const AlignedFrame& from, const AlignedFrame& to);
  // FROM_TO_TO: the motion from the first camera's frame to the second's (static_motion.h).
  RigidFlow(const Eigen::Matrix4f& from_to_to, const Intrinsics& from, const Intrinsics& to);
  // The cameras' motion between the two frames, as above.
  static Eigen::Matrix4f motion(const AlignedFrame& from, const AlignedFrame& to);
  // Where pixel (U, V) of FROM at DEPTH (along FROM's optical axis, world units) appears in TO; false
  // when it lies behind TO.
  bool target(float u, float v, float depth, Eigen::Vector2f& pixel) const;

 private:
  Eigen::Matrix3f rotation_;     // FROM camera to TO camera
  Eigen::Vector3f translation_;
  Intrinsics from_, to_;
};

}  // namespace lfg::fusion
