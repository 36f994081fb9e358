#pragma once
// What the 3D view shows at time t, following Rerun's model: static data ignores time; time-varying
// data shows its latest value at or before the cursor; a predicted frame is shown with the observed
// frame it was predicted from. Plain C++ over a Scene4D, no GL.
#include <Eigen/Core>
#include <vector>

#include "recon/scene.h"
#include "ui/timeline.h"

namespace lfg::ui {

struct VisibleInstance {
  int instance = 0;  // index into Scene4D::instances
  int pose = 0;      // index into its times / object_to_world
  bool is_future = false;
};

struct VisibleAt {
  int camera = -1;         // index into Scene4D::cameras of the frame at the cursor, -1 before the first
  int dynamic_frame = -1;  // index into Scene4D::dynamic_frames, -1 before the first
  bool is_future = false;  // the frame at the cursor is a prediction
  int predicted_from = -1; // its window's last observed frame (frame index), -1 for observed frames
  std::vector<VisibleInstance> instances;
};

// INSTANCE_HOLD: how long after its last pose an instance stays visible (one frame period, so it is on
// screen during its last frame); before its first pose and after that it is hidden.
VisibleAt visible_at(const Scene4D& scene, double t, FramePreference prefer, double instance_hold);

}  // namespace lfg::ui
