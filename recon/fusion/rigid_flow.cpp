#include "recon/fusion/rigid_flow.h"

#include <Eigen/LU>

namespace lfg::fusion {

Eigen::Matrix4f RigidFlow::motion(const AlignedFrame& from, const AlignedFrame& to) {
  return to.cam_to_world.inverse() * from.cam_to_world;
}

RigidFlow::RigidFlow(const AlignedFrame& from, const AlignedFrame& to)
    : RigidFlow(motion(from, to), from.intrinsics, to.intrinsics) {}

RigidFlow::RigidFlow(const Eigen::Matrix4f& from_to_to, const Intrinsics& from, const Intrinsics& to)
    : rotation_(from_to_to.topLeftCorner<3, 3>()), translation_(from_to_to.topRightCorner<3, 1>()), from_(from), to_(to) {}

bool RigidFlow::target(float u, float v, float depth, Eigen::Vector2f& pixel) const {
  const Eigen::Vector3f p(depth * (u - from_.cx) / from_.fx, depth * (v - from_.cy) / from_.fy, depth);
  const Eigen::Vector3f q = rotation_ * p + translation_;
  if (!(q.z() > 0)) return false;
  pixel = {to_.fx * q.x() / q.z() + to_.cx, to_.fy * q.y() / q.z() + to_.cy};
  return true;
}

}  // namespace lfg::fusion
