#pragma once
// The camera's height above the ground in one predicted frame, in that frame's own units. A dash
// camera rides at one height for a whole clip, so the height is a yardstick that every window sees
// afresh: window_chain.h sets each window's scale from it instead of inheriting the previous
// window's, and a model whose depth shrinks a little from a window's first frame to its last no
// longer shrinks the whole drive window after window (the usual scale recovery of monocular
// odometry from the road plane).
//
// The plane: RANSAC on the frame's ground candidates, then least squares (PCA) on the inliers. The
// candidates are the usable pixels (fusion's filter) of the lower part of the image that the model
// calls road; where it names fewer than min_points road pixels there, all usable lower pixels. A
// plane counts only when its normal is within max_tilt_deg of the camera's up axis (-y, OpenCV axes)
// and the camera is above it. Residuals are measured against the candidate plane's own height (a
// relative depth error e moves a ground point off the plane by about e times the height, at any
// distance), so every threshold is free of the frame's units.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "recon/prediction.h"

namespace lfg::fusion {

struct GroundOptions {
  float lower_fraction = 0.5f;       // candidates come from the image rows below this fraction of the height
  double max_tilt_deg = 25;          // plane normal to camera up axis
  double inlier_height_fraction = 0.1;   // a candidate within this share of the plane's height is an inlier
  double min_inlier_share = 0.3;     // of the candidates; fewer: no ground
  int min_points = 200;              // candidates and inliers both
  int max_candidates = 20000;        // subsampled evenly beyond this
  int iterations = 200;
  uint64_t seed = 1;
};

struct GroundFit {
  bool ok = false;
  double height = 0;                   // camera centre to the plane, in the frame's units
  Eigen::Vector3d normal{0, -1, 0};    // unit, camera frame, pointing up (towards the camera)
  int candidates = 0, inliers = 0;
};

// `keep` is fusion's per-pixel filter of the frame (filters.h); pixels it drops are never candidates.
GroundFit fit_ground(const PredictedFrame& frame, int width, int height, const std::vector<uint8_t>& keep,
                     const GroundOptions& options = {});

// The same on bare arrays: LOCAL_POINTS W*H*3 camera frame; LABELS W*H semantic classes, or null when
// there are none (then every usable lower pixel is a candidate).
GroundFit fit_ground(const std::vector<float>& local_points, const uint8_t* labels, int width, int height,
                     const std::vector<uint8_t>& keep, const GroundOptions& options = {});

// Where fit_ground finds no plane within max_tilt_deg (a road a model made a wall, which is a plane
// too): the least-squares plane of all the candidates (weighted to the near ones, as fit_ground's), its
// normal turned to max_tilt_deg from the camera's up axis instead of refused, through their weighted
// mean. Not ok only with fewer than min_points candidates or the camera not above it.
GroundFit fit_ground_turned(const std::vector<float>& local_points, const uint8_t* labels, int width, int height,
                            const std::vector<uint8_t>& keep, const GroundOptions& options = {});

}  // namespace lfg::fusion
