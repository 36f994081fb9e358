#pragma once
// A fused scene in metres. A dash camera rides at a known height above the road (a KITTI rig at 1.65
// m, a car's dash camera about 1.5 m), and fusion already fits the road plane in each frame
// (ground_height.h): the camera's height above it in world units, against the height in metres, is the
// scale from the model's units to metres.
#include <vector>

#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/ground_height.h"
#include "recon/fusion/window_chain.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::fusion {

// The camera's height above the road in world units: the median over up to SAMPLES observed frames,
// spread evenly over the clip, of each frame's road plane height (its window's units) times its window's
// scale. NaN when no sampled frame shows a road plane.
double camera_road_height(const Prediction& prediction, const std::vector<const PredictedFrame*>& observed,
                          const ChainResult& chain, FilteredFrames& filtered, const GroundOptions& options, int samples = 15);

// Multiplies every position of SCENE by S: points, cameras, moving objects (their points and poses),
// window placements, the voxel size. Rotations and intrinsics stay.
void scale_scene(Scene4D& scene, double s);

}  // namespace lfg::fusion
