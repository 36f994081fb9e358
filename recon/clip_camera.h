#pragma once
// The one camera of a clip, in network pixels, as the geometric steps that read the images take it
// (pose refinement, recon/pose; the travel read off the road, recon/fusion/road_travel.h): the clip's
// own when `predict` recorded it (a KITTI calib.txt, --intrinsics), since a known camera beats the
// model's estimate (a wrong focal length turns into wrong rotations, and into a wrong travel on the
// road); else the median of the model's estimates over every observed frame, not each window's own
// (the bundled model's per-window estimates on the highway clip spread over 139-148 px fx, and its
// refined drive turned 22.6 degrees end to end; 19.4 with one camera: PoseRefine.OneCameraForTheWholeClip).
#include "recon/prediction.h"

namespace lfg {

struct ClipCamera {
  Intrinsics intrinsics;  // invalid when neither is known
  bool recorded = false;  // the clip's own, not the model's median
};

ClipCamera clip_camera(const Prediction& prediction);

}  // namespace lfg
