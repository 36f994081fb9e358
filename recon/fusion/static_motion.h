#pragma once
// The camera's motion between two neighbouring frames from the flow of the static world. The refined
// cameras of a small model's windows are a few pixels out between two frames (kitti-seq1: the road's
// own flow departs from the refined cameras' by a median 1-6 px a step), which is more than a
// crossing pedestrian moves, so geometric motion measures residuals against the motion the road
// itself shows: the flowed road pixels, lifted at the road plane's depth, and the other static
// classes' pixels at their depth, solved by PnP with RANSAC from the refined cameras' motion.
#include <Eigen/Core>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/dense_flow.h"
#include "recon/fusion/road_contact_depth.h"

namespace lfg::fusion {

struct StaticMotionOptions {
  float inlier_px = 1.0f;   // RANSAC's reprojection threshold
  int min_inliers = 50;
  int max_points = 3000;    // flowed pixels used, evenly subsampled
};

// FROM_TO_TO: in, the refined cameras' motion from FROM's camera frame to TO's (world units); out, the
// solved one. Returns false, leaving it, when fewer than min_inliers pixels agree on a motion.
bool solve_static_motion(const AlignedFrame& from, const Intrinsics& to, const FlowField& flow, const RoadPlane& plane,
                         Eigen::Matrix4f& from_to_to, const StaticMotionOptions& options = {});

}  // namespace lfg::fusion
