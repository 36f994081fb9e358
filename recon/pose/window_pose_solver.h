#pragma once
// Geometric camera poses for the observed frames of one window, from point tracks and the model's
// depth: each track is lifted to 3D with the first frame's depth, every later camera is solved by
// PnP with RANSAC (OpenCV), then a small bundle adjustment (Ceres) refines the cameras, every track's
// depth and a depth scale per frame. The model's depth enters as a robust prior (Cauchy loss on log
// depth), so geometry wins where the model is wrong and the model fixes the scale, which
// reprojection alone cannot see.
//
// A road vehicle cannot slide sideways, and the adjustment knows it (a prior on each camera's travel
// across its heading): where the model's depth is wrong (cars driving alongside called near), turning
// the camera while sliding it sideways can explain the tracks best, and on the highway clip it did,
// 3-5 degrees a window on a straight road (docs/fusion-and-outputs.md, pose refinement).
//
// Conventions: frame 0 is the reference; poses are camera k to camera 0 (OpenCV axes), translation in
// the model's depth units; pixels are pixel centres 0..W-1.
#include <Eigen/Geometry>
#include <vector>

#include "recon/pose/feature_tracks.h"
#include "recon/prediction.h"

namespace lfg::pose {

// One frame's depth: row-major H x W camera z, or interleaved xyz local points (stride 3).
struct DepthMap {
  const float* values = nullptr;
  int width = 0, height = 0, stride = 1;
  double max_step = 1.15;  // neighbours further apart than this ratio are a depth edge
  // Bilinear depth at a pixel; NaN outside the map, on a depth edge, or where any neighbour is not a
  // positive finite depth.
  double at(const Eigen::Vector2d& pixel) const;
};

struct SolverOptions {
  double ransac_pixels = 2.0;      // PnP RANSAC inlier threshold
  int ransac_iterations = 200;
  double huber_pixels = 1.0;       // reprojection loss: quadratic below, linear above
  double depth_prior_sigma = 0.25; // prior on log depth (Cauchy scale): 25 % depth error is one sigma
  // A small model's depth is often wrong as a whole ramp across the image (it reads image position).
  // Each frame's prior then allows exp(tilt . (x, y)) at normalised image position (x, y), with this
  // Gaussian scale on each component of `tilt`; 0 holds the model's depth untilted. The tilt frees the
  // poses from the ramp; the fused depth keeps the model's (applying it measured worse,
  // docs/fusion-and-outputs.md).
  double depth_tilt_sigma = 3;
  // A road vehicle moves along its heading (it cannot slide sideways): a Gaussian prior on the angle, in
  // degrees, between each camera's travel from frame 0 and the two cameras' mean heading, across the image
  // only (a camera pitched on its mount is not penalised). 0 turns it off.
  double heading_sigma_deg = 2;
  int max_iterations = 50;
  double inlier_pixels = 2.0;      // what counts as an inlier in the report
  int min_tracks = 12;             // fewer usable tracks in a frame: that frame keeps its initial pose
};

struct WindowPoses {
  std::vector<Eigen::Isometry3d> cam_to_ref;  // per frame; frame 0 is the identity
  std::vector<double> depth_scale;            // per frame; frame 0 is 1
  std::vector<Eigen::Vector2d> depth_tilt;    // per frame: the model's depth is off by exp(tilt . (x, y))
  double error_before = 0;  // median reprojection error (pixels) with the initial poses, after fitting depths
  double error_after = 0;   // the same with the solved poses
  int tracks = 0;           // tracks with a usable depth in frame 0
  int observations = 0;     // their observations in frames 1..
  int inliers = 0;          // observations within inlier_pixels after the solve
};

// `depth[f]` and `initial[f]` per frame (initial[0] is ignored: the identity). Frames are solved only
// where enough tracks reach them; the rest keep their initial pose and scale 1.
WindowPoses solve_window_poses(const std::vector<Track>& tracks, const std::vector<DepthMap>& depth,
                               const Intrinsics& K, const std::vector<Eigen::Isometry3d>& initial,
                               const SolverOptions& options = {});

}  // namespace lfg::pose
