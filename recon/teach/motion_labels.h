#pragma once
// Motion pseudo-labels for teacher files (`lfg4d teach`), the rule of the LFG paper (Sec. 3.4) with
// tools this project has in place of its teachers:
//  - instances in the window's first frame: connected regions of vehicle and person pixels (a
//    segmenter's, in place of Grounded SAM2; without semantics there are none), cut where the depth
//    jumps by more than 5 %, so a parked car touching a driving one in the image is another object
//    (recon/fusion/object_regions.h);
//  - 2D tracks: every pixel of an instance is carried frame to frame by dense optical flow (OpenCV's
//    DIS, in place of CoTracker3), and dropped where the forward and backward flow disagree;
//  - 3D displacement: tracked pixels are lifted with the teacher's world points; d_t is the median
//    over the tracks alive in frames t and t+1 of their 3D step (the paper takes the step of the
//    mean point; a median resists tracks that slip off the object's edge onto the background). The
//    instance is dynamic when d_t exceeds `threshold` times the window's mean point distance (pi3's
//    normalisation, so the rule does not depend on the teacher's scale) on at least
//    `min_moving_steps` steps;
//  - forward-backward check: a track is dropped where the backward flow misses its start by more
//    than `max_flow_error` px plus a tenth of the flow (fast objects' flow is less exact);
//  - masks, in every frame: that frame's own object regions that a quarter or more of a dynamic
//    instance's tracks land in (the segmenter's outline, not the flow's spread).
// World points are the teacher's own world frame, which already compensates the ego-motion.
#include <vector>

#include "recon/prediction.h"

namespace lfg::teach {

struct MotionLabelOptions {
  // tau: 3D step per frame / the window's mean point distance. The synthetic street's slowest moving
  // cars step 0.011-0.015 at 10 Hz, its parked ones stay under 0.002 with exact geometry.
  double threshold = 0.005;
  int min_moving_steps = 3;    // K_min, of the window's N+M-1 steps
  int min_pixels = 20;         // smaller first-frame regions are not instances
  double max_flow_error = 1.0; // px (plus 10 % of the flow): forward-backward disagreement that drops a track
};

struct MotionLabelReport {
  int instances = 0, dynamic = 0;
};

// Fills `motion` (0 or 1 per pixel) of every frame of one window, given in time order with its
// images and world points (semantics: all frames or none; without, nothing is labelled).
MotionLabelReport label_motion(std::vector<PredictedFrame>& window, int width, int height,
                               const MotionLabelOptions& options = {});

}  // namespace lfg::teach
