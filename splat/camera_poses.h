#pragma once
// Camera poses as trajectory files want them: one pose per video frame and a clean rotation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "recon/scene.h"

namespace lfg::splat {

// One camera per video frame, in time order. Overlapping windows observe a frame more than once
// (the first, already chained, pose is kept); several windows predict the same future frame (the
// latest prediction, the one with the shortest horizon, is kept).
std::vector<const SceneCamera*> cameras_per_frame(const Scene4D& scene, bool future);

// The rotation nearest to the upper-left 3x3 block (chained poses can carry rounding or scale) as a
// unit quaternion with w >= 0, and the optical centre.
Eigen::Quaterniond pose_rotation(const Eigen::Matrix4f& cam_to_world);
inline Eigen::Vector3d pose_centre(const Eigen::Matrix4f& cam_to_world) {
  return cam_to_world.topRightCorner<3, 1>().cast<double>();
}

}  // namespace lfg::splat
