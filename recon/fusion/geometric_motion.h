#pragma once
// Moving vehicles and people from geometry (`--motion geometric`): the optical flow of the observed
// frames set against the flow the static world would make with the refined cameras.
//  1. candidates: each frame's connected vehicle and person regions of the semantic source, cut where
//     the depth jumps (object_regions.h); smaller than min_pixels, none;
//  2. depth: each region stands on the road (road_contact_depth.h, the frame's road plane from
//     ground_height.h); a region that touches no road keeps the model's depth;
//  3. residual: between each observed frame and the next, dense flow (dense_flow.h, forward-backward
//     checked, guided by the static world's flow from the refined cameras at those depths) minus the
//     static world's flow at that depth (rigid_flow.h), with the cameras' motion
//     re-solved from the road's and the other static classes' own flow (static_motion.h), per pixel,
//     less what a depth error of up to depth_tolerance explains; a region's step is the median over
//     its pixels (a fifth of bad flow moves a median little);
//  4. tracks: a region follows into the next frame's region that most of its flowed pixels land in
//     (link_share of them at least), so one object is one track over the whole clip;
//  5. rule: a track moves when the median of its steps' residuals exceeds min_residual_px AND the
//     speed that residual means at the region's depth (|residual| x depth / (focal x frame step), the
//     least motion across the line of sight that explains it) exceeds min_speed_mps. The pixel floor
//     is the flow's and the cameras' noise; the speed floor keeps near things, whose pixels move
//     most for a given depth error, from moving at walking pace; a track of fewer than min_steps
//     steps needs both floors times min_steps / steps. Metres: the road plane's height is
//     camera_height_m;
//  6. parts: moving tracks whose regions touch at like depths in most of their common frames are one
//     object (the depth cut of step 1 split it), one region per frame under one track number.
// A car alongside at the camera's speed has no flow; standing on the road beside the camera, the
// static world would have it stream past: it moves. A parked car streams past as the static world does.
// What the rule cannot see: motion along the line of sight (a car straight ahead pulling away), whose
// residual is the expansion of its image, small across the line of sight.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/dense_flow.h"
#include "recon/fusion/ground_height.h"

namespace lfg::fusion {

struct GeometricMotionOptions {
  float min_residual_px = 0.5f;  // per frame step, in the prediction's pixels
  float min_speed_mps = 1.0f;
  float camera_height_m = 1.5f;  // a dash camera's height over the road: what a metre is
  // A depth this far off (as a share of the flow the camera's travel makes there) is not motion: the
  // residual's part along that flow, up to this share of it, is taken out first.
  float depth_tolerance = 0.25f;
  float depth_jump = 0.05f;      // object_regions.h
  int min_pixels = 20;
  float link_share = 0.3f;
  // Two moving tracks whose regions touch in at least half of the frames both are seen in, at median
  // depths at most this ratio apart, are one object (the depth cut split it): its parts' regions are
  // one region under one track number.
  float part_depth_ratio = 1.3f;
  // A track of fewer steps than this needs more to move: both floors times min_steps / steps. A region
  // the segmenter shows for a frame or two has one or two residuals, too few for a median to mean much
  // on real video (on the highway clip 94 of 113 moving tracks were such, at 1-2 m/s), yet a car that
  // just came into view moves as surely as one seen for long.
  int min_steps = 3;
  float max_flow_error = 1.0f;   // dense_flow.h's forward-backward check, px
  bool road_contact = true;      // false: the model's depth everywhere (to measure what the road gives)
  bool static_motion = true;     // the cameras' motion re-solved from the static world's flow (static_motion.h)
  GroundOptions ground;
};

// One candidate object followed through the frames, and the verdict.
struct MotionTrack {
  int id = 0;
  uint8_t label = 1;                  // majority class (vehicle or person)
  int first_frame = 0, last_frame = 0;  // frame_index of its first and last frame
  int frames = 0, steps = 0;          // frames it is seen in; steps with a residual
  int contact_steps = 0;              // steps whose depth came from the road
  float residual_px = 0, speed_mps = 0;  // medians over its steps
  bool moving = false;
  int part_of = 0;                    // the track whose object it is part of (itself, unless merged)
};

struct GeometricMotionResult {
  struct Region {
    int track = 0;                  // index into tracks
    std::vector<uint32_t> pixels;   // sorted
  };
  std::vector<std::vector<Region>> moving;  // per frame (in the order given), the moving tracks' regions
  std::vector<MotionTrack> tracks;          // every candidate, moving or not
  int frames_without_road = 0;              // no road plane of their own (the last one found stands in)
};

// FRAME(k): observed frame k of COUNT (time order) in the world frame, its source with semantics;
// FLOW(k, GUIDE): flow from frame k to k+1, where GUIDE (CV_32FC2) is where each pixel of k would land
// if the world stood still (dense_flow.h guided_flow). TIMES: seconds per frame.
using FlowSource = std::function<FlowField(int, const cv::Mat&)>;
GeometricMotionResult geometric_motion(int count, const std::function<AlignedFrame(int)>& frame,
                                       const FlowSource& flow, const std::vector<double>& times,
                                       const GeometricMotionOptions& options);

}  // namespace lfg::fusion
