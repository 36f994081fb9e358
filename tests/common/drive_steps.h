#pragma once
// How a fused drive moves, for the real-clip tests (KITTI, highway): of the steps between consecutive
// observed cameras, how many go forward, along the earlier camera's own viewing axis, and how many go
// back along the drive (the first observed camera to the last); the path's length over that distance;
// and how far the last observed camera is turned from the first.
#include <Eigen/Geometry>
#include <cmath>

#include "recon/scene.h"

namespace lfg::test {

struct DriveSteps {
  int steps = 0, forward = 0, backward_along_drive = 0;
  double path_ratio = 0;
  double end_rotation_deg = 0;
};

inline DriveSteps drive_steps(const Scene4D& scene) {
  DriveSteps d;
  const SceneCamera *previous = nullptr, *first = nullptr;
  for (const SceneCamera& c : scene.cameras) {
    if (!c.is_future && !first) first = &c;
    if (c.is_future) continue;
    if (previous && c.frame_index > previous->frame_index) {
      ++d.steps;
      const Eigen::Vector3f step = c.cam_to_world.topRightCorner<3, 1>() - previous->cam_to_world.topRightCorner<3, 1>();
      d.forward += (previous->cam_to_world.topLeftCorner<3, 3>().transpose() * step).z() > 0;
    }
    if (!c.is_future) previous = &c;
  }
  if (first && previous) {
    const Eigen::Vector3f drive = previous->cam_to_world.topRightCorner<3, 1>() - first->cam_to_world.topRightCorner<3, 1>();
    const SceneCamera* before = nullptr;
    double length = 0;
    for (const SceneCamera& c : scene.cameras) {
      if (c.is_future) continue;
      if (before && c.frame_index > before->frame_index) {
        const Eigen::Vector3f step = c.cam_to_world.topRightCorner<3, 1>() - before->cam_to_world.topRightCorner<3, 1>();
        d.backward_along_drive += step.dot(drive) < 0;
        length += step.norm();
      }
      before = &c;
    }
    d.path_ratio = drive.norm() > 0 ? length / drive.norm() : 0;
    const Eigen::Matrix3d turn = (first->cam_to_world.topLeftCorner<3, 3>().transpose() *
                                  previous->cam_to_world.topLeftCorner<3, 3>()).cast<double>();
    d.end_rotation_deg = Eigen::AngleAxisd(turn).angle() * 180 / M_PI;
  }
  return d;
}

}  // namespace lfg::test
