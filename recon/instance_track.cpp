#include "recon/instance_track.h"

#include <algorithm>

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
    t.times.push_back(inst.times[k]);
    last = inst.times[k];
    t.last_frame = k < inst.frame_index.size() ? inst.frame_index[k] : -1;
  }
  t.duration = last - first;
  if (t.duration > 0) t.speed = t.length / t.duration;
  return t;
}

std::optional<double> speed_at(const InstanceTrack& track, double t) {
  const size_t n = std::min(track.path.size(), track.times.size());
  if (n < 2) return std::nullopt;
  // The step [k, k+1] whose end is the first pose after T, kept within the path.
  size_t k = 0;
  while (k + 2 < n && track.times[k + 1] <= t) ++k;
  const double dt = track.times[k + 1] - track.times[k];
  if (dt <= 0) return std::nullopt;
  return (track.path[k + 1] - track.path[k]).norm() / dt;
}

}  // namespace lfg
