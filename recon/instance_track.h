#pragma once
// A moving object's track as people read it: where it went (its origin's path through its observed
// poses), how far and how fast. scene.json lists it per instance and the viewer's hover shows it; both
// derive it from the poses, so a scene written before the track was listed reads the same.
#include <Eigen/Core>
#include <vector>

#include "recon/scene.h"

namespace lfg {

struct InstanceTrack {
  std::vector<Eigen::Vector3f> path;  // the object's origin at each observed pose (world frame)
  double length = 0;                  // along the path, world units
  double duration = 0;                // seconds from its first observed pose to its last
  double speed = 0;                   // length / duration, world units per second (0 for one pose)
  int first_frame = -1, last_frame = -1;
};

InstanceTrack instance_track(const DynamicInstance& instance);

}  // namespace lfg
