#pragma once
// Prediction (or ground truth) -> Scene4D: windows chained into one world frame, pixels filtered,
// static pixels of all observed frames fused into a voxel cloud, moving pixels kept per time step,
// grouped into tracked rigid instances, and each window's predicted frames fused apart
// (Scene4D::predicted_cloud, future DynamicFrames, DynamicInstance::predicted poses) so
// predictions can be compared with what was later observed.
//
// Observed frames that several windows share are fused once, from the earliest window that has them
// (its camera is the trajectory's). Moving pixels come from FuseOptions::motion (motion_source.h): the
// motion head, the geometric method (geometric_motion.h), both or none. The geometric method's tracks
// are the moving objects' identities over the whole clip (the object tracker follows them).
#include <string>
#include <vector>

#include "recon/fusion/clusters.h"
#include "recon/fusion/filters.h"
#include "recon/fusion/geometric_motion.h"
#include "recon/fusion/motion_source.h"
#include "recon/fusion/object_tracker.h"
#include "recon/fusion/window_chain.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::fusion {

struct FuseOptions {
  FilterOptions filter;
  ChainOptions chain;               // chain.max_motion also decides which pixels are moving
  float voxel_size = 0;             // world units; 0 = voxel_fraction * median depth of the observed frames
  float voxel_fraction = 0.005f;
  bool fuse_future = true;
  // Held-out frames, for scoring the scene against frames it was not built from (`lfg4d eval --scene
  // DIR --photometric`): with K >= 2, every K-th observed frame (the K-th, 2K-th, ... by time) adds
  // nothing to the static cloud or the moving things; its camera and image stay, marked held_out.
  // The chain still uses every frame: held out is what the scene shows, not what the model saw. The
  // geometric motion check's flow skips them (from the frame before to the frame after), so what moves
  // is decided without their images. 0 holds out nothing.
  int hold_out_every = 0;
  // Both by measurement (docs/fusion-and-outputs.md, "Where motion comes from"): the motion head finds
  // nothing on real video, the geometric check the highway's passing cars; on ground truth the head's.
  MotionSource motion = MotionSource::Both;
  // Metres: the scene is scaled so that the camera rides this far above the road (metric_scale.h);
  // camera_height_from says why (recorded as Scene4D::scale_from). 0 keeps the model's units. Ground
  // truth is in metres already and is never scaled.
  double camera_height = 0;
  std::string camera_height_from;
  ClusterOptions clusters;
  ObjectTrackOptions tracking;
  GeometricMotionOptions geometric;
};

struct FuseReport {
  FilterCounts observed, future;    // per-rule pixel counts
  size_t moving_pixels = 0, out_of_grid = 0;
  int observed_frames = 0, future_frames = 0, segments = 1;
  int held_out_frames = 0;          // observed frames kept out of the clouds (FuseOptions::hold_out_every)
  std::string motion_source;        // "model", "geometric", "both", "none": what was used (`both` without a
                                    // motion head is "geometric", and so on)
  std::vector<MotionTrack> motion_tracks;  // the geometric method's candidates, moving or not
  // Of the observed frames' kept pixels (with semantics), the share of the vehicle pixels that are
  // moving, and of all the others; -1 when unknown.
  double moving_vehicle_share = -1, moving_other_share = -1;
  std::string chain_scale;          // "ground" or "overlap" (window_chain.h)
  int ground_scaled_windows = 0;    // windows whose scale came from the road plane
  double road_height = 0;           // the camera's height above the road in the model's units (0: not fitted)
  int filtered_frames = 0;          // frames the filter ran on (each once: filtered_frames.h)
  int filter_requests = 0;          // masks the steps asked for (chaining, road planes, voxel size, fusion)
  std::vector<std::string> warnings;
};

// Throws lfg::Error for an empty or inconsistent prediction, a window without overlap (unless
// options.chain.allow_gaps), a prediction without a single usable pixel and hold_out_every 1, below 0
// or above the observed frame count (it would hold out none), and motion "geometric" without the
// observed frames' semantics and images ("model" and "both" take what there is, and warn when that is
// nothing).
Scene4D fuse_prediction(const Prediction& prediction, const FuseOptions& options, FuseReport* report = nullptr);

// Checks sizes of every per-frame map against the prediction's W x H; throws naming the frame and map.
void validate_prediction(const Prediction& prediction);

}  // namespace lfg::fusion
