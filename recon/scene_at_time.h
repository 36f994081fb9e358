#pragma once
// The one rule for what a 4D scene shows at time t, shared by `lfg4d render`, `lfg4d figure` and the
// viewer (Rerun's model): static data ignores time; time-varying data (cameras, dynamic frames,
// instance poses) shows its latest value at or before t, nothing before its first; when an observed
// and a predicted frame share that time, `FramePreference` decides. Plain C++ over a Scene4D.
#include <vector>

#include "recon/scene.h"

namespace lfg {

// Times within this of each other are the same instant (clip times come from frame rates).
inline constexpr double kTimeEpsilon = 1e-6;

// Which frame wins when an observed and a predicted frame share the latest time at the cursor.
enum class FramePreference { Observed, Predicted };

// Latest item at or before T among TIMES / IS_FUTURE (sorted by time; observed before predicted at
// equal times), ties broken by PREFER: the first observed item, or the most recent prediction.
// -1 before the first item. Shared by ticks, cameras, dynamic frames and instance poses.
int latest_index(const std::vector<double>& times, const std::vector<bool>& is_future, double t,
                 FramePreference prefer);

struct VisibleInstance {
  int instance = 0;  // index into Scene4D::instances
  int pose = 0;      // index into its times / object_to_world
  bool is_future = false;
};

struct VisibleAt {
  int camera = -1;         // index into Scene4D::cameras of the frame at t, -1 before the first
  int dynamic_frame = -1;  // index into Scene4D::dynamic_frames, -1 before the first
  bool is_future = false;  // the frame at t is a prediction
  int predicted_from = -1; // its window's last observed frame (frame index), -1 for observed frames
  std::vector<VisibleInstance> instances;
};

// INSTANCE_HOLD: how long after its last pose an instance stays visible (one frame period, so it is on
// screen during its last frame); before its first pose and after that it is hidden.
VisibleAt visible_at(const Scene4D& scene, double t, FramePreference prefer, double instance_hold);

// Median spacing of TIMES (increasing; times within kTimeEpsilon count once); 0 for fewer than two.
double median_spacing(const std::vector<double>& times);
// The scene's frame period: the median spacing of its camera times (of its dynamic frames when it has
// no cameras). The viewer's timeline and `lfg4d render` hold instances this long after their last pose.
double frame_period(const Scene4D& scene);

}  // namespace lfg
