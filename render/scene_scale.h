#pragma once
// How big a scene is, so grids, frustums and orbit distances look right whatever the model's scale
// (a small model's scene can be 3 units across for a 60 m drive). Used by `lfg4d render` and the viewer.
#include <Eigen/Core>

#include "recon/scene.h"

namespace lfg::render {

// Sizes derived from the scene, so grids and frustums look right whatever the model's scale.
struct SceneScale {
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  float extent = 10;        // robust radius of the static cloud and trajectory
  // The robust bounding box centre and extent come from (what the orbit view is fitted to).
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(-5), hi = Eigen::Vector3f::Constant(5);
  float ground_y = 1.5f;    // world y of the ground plane (y points down in the first camera's axes)
  float frustum_depth = 0.5f;
  float grid_step = 1;
};
SceneScale measure_scene(const Scene4D& scene);

}  // namespace lfg::render
