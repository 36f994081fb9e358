#pragma once
// A fused scene carried into another world frame. A long clip runs in parts (pipeline/clip_parts.h),
// each fused in its own world (its first camera's frame); a rigid move puts each part where the part
// before it left the shared frames, so every part of the clip lives in one world.
#include <Eigen/Core>

#include "recon/scene.h"

namespace lfg::fusion {

// Applies the rigid transform NEW_FROM_OLD (rotation and translation, no scale) to every position and
// pose of SCENE: points, cameras, moving objects' poses (their points are in their own frame),
// window placements; the sky map is resampled so each world direction keeps its colour. Units and the
// voxel size stay.
void move_scene(Scene4D& scene, const Eigen::Matrix4f& new_from_old);

// The sky map (sky_map.h's convention) of a world turned by ROTATION (new from old).
cv::Mat turn_sky_map(const cv::Mat& sky, const Eigen::Matrix3d& rotation);

}  // namespace lfg::fusion
