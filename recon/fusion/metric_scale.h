#pragma once
// A fused scene in metres. A dash camera rides at a known height above the road (a KITTI rig at 1.65
// m, a car's dash camera about 1.5 m), and fusion already fits the road plane in each frame
// (ground_height.h): the camera's height above it in world units, against the height in metres, is the
// scale from the model's units to metres.
#include <vector>

#include "recon/fusion/window_chain.h"
#include "recon/scene.h"

namespace lfg::fusion {

// The camera's height above the road in world units: the median over the windows of the heights the
// chain measured (ChainResult::road_heights). NaN when no window found a road plane.
double camera_road_height(const ChainResult& chain);

// Multiplies every position of SCENE by S: points, cameras, moving objects (their points and poses),
// window placements, the voxel size. Rotations and intrinsics stay.
void scale_scene(Scene4D& scene, double s);

}  // namespace lfg::fusion
