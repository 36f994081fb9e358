#pragma once
// How a fused drive moves, for the real-clip tests (KITTI, highway): of the steps between consecutive
// observed cameras, how many go forward, along the earlier camera's own viewing axis.
#include "recon/scene.h"

namespace lfg::test {

struct DriveSteps {
  int steps = 0, forward = 0;
};

inline DriveSteps drive_steps(const Scene4D& scene) {
  DriveSteps d;
  const SceneCamera* previous = nullptr;
  for (const SceneCamera& c : scene.cameras) {
    if (c.is_future) continue;
    if (previous && c.frame_index > previous->frame_index) {
      ++d.steps;
      const Eigen::Vector3f step = c.cam_to_world.topRightCorner<3, 1>() - previous->cam_to_world.topRightCorner<3, 1>();
      d.forward += (previous->cam_to_world.topLeftCorner<3, 3>().transpose() * step).z() > 0;
    }
    previous = &c;
  }
  return d;
}

}  // namespace lfg::test
