#pragma once
// The camera's travel read off the road (`--travel road`). Pose refinement (recon/pose) solves each
// window's cameras from point tracks lifted with the model's depth, so their travel is in the units of
// the tracked points' depth, and those are mostly far (buildings, trees, other cars) where a small
// model's depth is squeezed: on kitti-seq1 the refined path came out 0.38 of the truth in the road's
// metres (lfg-street-11), on the highway about a tenth. The road near the camera is where the depth is
// right (road_depth.h), and it is a plane: a road pixel's point is where its ray meets the plane, so
// the flow of the road pixels from one frame to the next (dense_flow.h) gives the camera's motion and the plane's tilt (the
// plane's homography), the translation in units of the camera's height and nothing else. Each window's travel
// is then scaled to it, about its first observed camera; rotations, depth and the window's placement
// by the chain (window_chain.h, on the road's height) stay.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "recon/fusion/road_depth.h"
#include "recon/fusion/window_chain.h"
#include "recon/prediction.h"

namespace lfg::fusion {

struct RoadTravelOptions {
  GroundOptions ground = RoadDepthOptions{}.ground;  // the plane the flow starts from: road_depth.h's rule
  // The plane whose camera height is the travel's unit: the chain's (window_chain.h), whose heights
  // make the scene's metres (metric_scale.h), fitted to every pixel with a depth.
  GroundOptions unit_plane = ChainOptions{}.ground;
  // Road pixels whose ray meets the plane beyond this many camera heights move too little between
  // frames to tell a translation (a tenth of a pixel at 448 px wide and 30 heights, for a 2 % step).
  double max_distance_over_height = 30;
  // The share of the road pixels, most textured first, whose flow is used: blank asphalt has none to
  // follow (road_travel.cpp).
  double textured_share = 0.05;
  int min_points = 100;     // road pixels with a checked flow; fewer: no travel from this pair
  int max_points = 4000;    // subsampled evenly beyond this
  double huber_pixels = 1.0;  // reprojection loss: quadratic below, linear above
  int iterations = 10;        // Gauss-Newton steps
  // Passes of the flow, each guided by the last one's motion on the road plane (the first by the refined
  // poses'): a near road pixel moves further than DIS's search follows (road_travel.cpp). The translation
  // alone is solved until a pass changes it by at most `settled` of itself, then all eight unknowns in
  // `passes` more; at most max_passes in all.
  int passes = 3;
  double settled = 0.05;
  int max_passes = 12;
  // The windows whose road travel, measured from the poses', starts every window's measurement
  // (road_travel.cpp says why): every this many.
  int first_look_every = 4;
  // A window's travel changes only where the road's and the refinement's disagree by more than this
  // ratio either way: the flow's own noise is a few per cent.
  double min_change = 1.05;
};

// One pair of frames: camera b's motion from camera a (X_b = R X_a + t, camera coordinates) and the
// road's normal in camera a, the translation in the units of the plane's height. All eight are solved
// from the flow (the road plane's homography, R + t n^T / h): the refined rotation is a few tenths of a
// degree off on kitti-seq1 (lfg-street-11), and the model's plane some degrees, each of which the
// travel takes up otherwise.
struct RoadMotion {
  bool ok = false;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal{0, -1, 0};
  int points = 0;               // road points used
  double median_error_px = 0;   // their reprojection error at the solution
};

// A road pixel of frame a (pixel centres 0..W-1) and where frame b sees it.
struct RoadMatch {
  Eigen::Vector2d a, b;
};

// MATCHES of frame a's road in frame b; K the pinhole of both frames; (R, T) camera b's motion from camera a to start from; PLANE the road of frame a in its
// camera coordinates (its normal to start from, its height the unit). Not ok with too few road pixels,
// or where the solved normal leaves the road's (more than options.ground.max_tilt_deg from up).
// Translation: t alone, R and the normal held. All: the eight.
enum class RoadUnknowns { Translation, All };
RoadMotion road_motion(const std::vector<RoadMatch>& matches, const Intrinsics& k, const Eigen::Matrix3d& r,
                       const Eigen::Vector3d& t, const GroundFit& plane, const RoadTravelOptions& options = {},
                       RoadUnknowns unknowns = RoadUnknowns::All);

struct RoadTravelReport {
  int windows = 0;             // windows with two or more observed frames
  int measured = 0;            // of them, with the road's travel from at least one pair
  int changed = 0;             // of those, whose travel was scaled
  std::vector<double> factor;  // per window: the road's travel over the refinement's (NaN: not measured)
  int flows = 0;               // optical flows computed (each a pass over one pair of frames)
  double seconds = 0;
};

// Scales each window's camera centres about its first observed camera by the road's travel over the
// poses' (observed and predicted frames alike) and recomputes the world points. Needs semantics and
// images on the observed frames (a window without is left as it is). Records "travel": "road" in the
// prediction's options, and the report under "road_travel" (windows, measured, changed, flows,
// factor[] per window index, null where not measured; not the seconds, so a prediction stays one file).
RoadTravelReport apply_road_travel(Prediction& prediction, const RoadTravelOptions& options = {});

}  // namespace lfg::fusion
