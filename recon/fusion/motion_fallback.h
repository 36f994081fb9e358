#pragma once
// Motion masks from geometry alone, for a model without a motion head (plain pi3). The paper's
// pseudo-label rule (model-architecture.md §8, "Motion pseudo-labels"): a connected region is
// dynamic when its mean 3D position, after ego-motion compensation, moves more than a threshold in
// the majority of the frames it is seen in. Here the world frame already compensates ego-motion,
// and the regions come from geometry instead of Grounded-SAM/CoTracker:
//  1. candidates: pixels whose 3D point, seen from one of the nearest frames, lies in front of the
//     surface that frame observes there (the point has left: something moved; an occluder in front
//     is no evidence and is ignored); with semantics, only movable classes (vehicle, person);
//  2. regions: connected components of candidates (clusters.h), tracked across frames by centroid;
//  3. rule: a track is dynamic when its centroid moves by more than move_rtol * its depth per frame
//     step in more than `majority` of its steps (and at least min_moving_steps of them);
//  4. each dynamic region grows from its flagged pixels (often only the bands where the object covered
//     or uncovered background) to the 3D-connected object: pixels of a movable class with semantics,
//     else within 1.5 region radii of its centroid.
#include <cstdint>
#include <functional>
#include <vector>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/clusters.h"

namespace lfg::fusion {

struct MotionFallbackOptions {
  float reprojection_rtol = 0.05f;  // the observed surface lies this fraction of depth behind the point
  // Frames on each side whose view is compared: a car driving ahead a few m/s faster than the ego
  // moves away by less than 5 % of its depth in one frame step, but more over several (on the synthetic
  // street at 10 Hz, 1 frame finds 0 of 3 moving cars, 3 frames 2 of them, 6 frames all 3).
  int neighbour_frames = 6;
  float move_rtol = 0.01f;          // per-step centroid motion threshold, fraction of the region's depth
  float majority = 0.5f;            // share of a track's steps that must move (strictly more than)
  int min_moving_steps = 1;
  ClusterOptions clusters;
};

struct MotionFallbackResult {
  std::vector<std::vector<uint32_t>> moving_pixels;  // per frame (in the order given), sorted
  int regions = 0, dynamic_tracks = 0, static_tracks = 0;
};

// frame(k) returns observed frame k of `count` (in time order) in the world frame.
MotionFallbackResult geometric_motion(int count, const std::function<AlignedFrame(int)>& frame,
                                      const std::vector<double>& times, const MotionFallbackOptions& options);

}  // namespace lfg::fusion
