#pragma once
// INTERNAL (includes torch): depth that a driving scene gives for free, on frames without a geometry
// teacher. The road is a plane, so each road pixel's depth is where its ray meets that plane; a car or
// a person stands on the road, and a vertical surface keeps one depth up an image column, so each of
// their pixels has the depth of the road where its column's run of object pixels touches it.
//
// Why: against kitti-raw-lidar's LiDAR (measuring only) the street students' road depth, relative to
// the clip's median scale, falls from 0.79 of the truth at 0-8 m to 0.30 at 40-80 m, and their cars'
// from 1.26 to 0.23 (lfg-street-7 at step 500): the far scene is squeezed near, which is most of the
// AbsRel of 0.29. The photometric loss did not correct it in stages 1-7.
//
// The targets are fusion's (recon/fusion/road_depth.h, the depths `--depth road` sets at inference):
// the road plane fitted to the nearer half of the student's own road points (no camera height or
// pitch needed, scale-free), its normal within 10 degrees of the camera's up axis (turned there where
// the student's road leans further, so a road made a wall is pulled back to a road), and cars and people
// standing on it, each region taking its columns' feet. They are detached: the depth moves to the
// plane, the plane does not move to the depth. The loss is the mean |log z - log z*| over
// the pixels that have a target, or (RoadWeighting::kPerRow) the mean over image rows of each row's
// mean: the road narrows to the horizon, so per pixel the near rows outweigh the far ones many times,
// and lfg-street-8 (per pixel) learned the near road (AbsRel 0.07 at 0-8 m) but left the road at
// 15-25 m at 0.56 of the truth.
//
// Stages lfg-street-8 to -10 trained on this loss's earlier targets of its own (a least-squares plane
// turned to within 10 degrees, and no target for a column whose foot is hidden); they reproduce at
// commit 567c742. lfg-street-11 trained on fusion's without the turned plane (a road that fitted no
// plane within 10 degrees had no target); it reproduces at commit bb68205.
#include <torch/types.h>

namespace lfg::train {

enum class RoadWeighting { kPerPixel, kPerRow };

// local_points [B,F,H,W,3] camera-frame points; classes [B,F,H,W] int64 class per pixel (SemanticClass,
// recon/semantics.h), -1 where unknown. Returns the per-frame loss [B,F] and, in *has_target [B,F]
// (float 0/1), the frames with any target: road enough to fit a plane.
torch::Tensor road_geometry_loss(const torch::Tensor& local_points, const torch::Tensor& classes,
                                 RoadWeighting weighting, torch::Tensor* has_target);

// The part, for tests: the depth targets [H,W] (0 where none) of one frame's points [H,W,3] (detached,
// CPU float) and classes [H,W].
torch::Tensor road_geometry_targets(const torch::Tensor& points, const torch::Tensor& classes);

}  // namespace lfg::train
