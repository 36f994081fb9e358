#pragma once
// A moving object's track as people read it: where it went (its origin's path through its observed
// poses), how far and how fast, on the whole and at one time. scene.json lists it per instance, the
// viewer's hover and its measuring tool show it; all derive it from the poses, so a scene written
// before the track was listed reads the same.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "recon/scene.h"

namespace lfg {

struct InstanceTrack {
  std::vector<Eigen::Vector3f> path;  // the object's origin at each observed pose (world frame)
  std::vector<double> times;          // of each point of the path, seconds
  double length = 0;                  // along the path, world units
  double duration = 0;                // seconds from its first observed pose to its last
  double speed = 0;                   // length / duration, world units per second (0 for one pose)
  int first_frame = -1, last_frame = -1;
};

InstanceTrack instance_track(const DynamicInstance& instance);

// How fast the object went at time T, world units per second: along the step of the path between the
// observed poses around T (before the first pose: the first step; after the last: the last step). A
// car that brakes reads slower late in its track than its mean speed says. None without a step of
// positive duration (fewer than two observed poses).
std::optional<double> speed_at(const InstanceTrack& track, double t);

}  // namespace lfg
