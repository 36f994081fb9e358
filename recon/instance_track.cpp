#include "recon/instance_track.h"

namespace lfg {

InstanceTrack instance_track(const DynamicInstance& inst) {
  InstanceTrack t;
  double first = 0, last = 0;
  for (size_t k = 0; k < inst.object_to_world.size() && k < inst.times.size(); ++k) {
    if (k < inst.is_future.size() && inst.is_future[k]) continue;
    const Eigen::Vector3f p = inst.object_to_world[k].topRightCorner<3, 1>();
    if (t.path.empty()) {
      first = inst.times[k];
      t.first_frame = k < inst.frame_index.size() ? inst.frame_index[k] : -1;
    } else {
      t.length += (p - t.path.back()).norm();
    }
    t.path.push_back(p);
    last = inst.times[k];
    t.last_frame = k < inst.frame_index.size() ? inst.frame_index[k] : -1;
  }
  t.duration = last - first;
  if (t.duration > 0) t.speed = t.length / t.duration;
  return t;
}

}  // namespace lfg
