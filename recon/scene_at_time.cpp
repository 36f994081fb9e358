#include "recon/scene_at_time.h"

#include <algorithm>

namespace lfg {

int latest_index(const std::vector<double>& times, const std::vector<bool>& is_future, double t,
                 FramePreference prefer) {
  auto after = std::upper_bound(times.begin(), times.end(), t + kTimeEpsilon);
  if (after == times.begin()) return -1;
  int last = static_cast<int>(after - times.begin()) - 1;
  int first = last;
  while (first > 0 && times[last] - times[first - 1] <= kTimeEpsilon) --first;
  // Among items at the latest time: the first observed one, or the most recent prediction.
  const bool want_future = prefer == FramePreference::Predicted;
  if (want_future) {
    for (int i = last; i >= first; --i)
      if (is_future[i]) return i;
    return last;
  }
  for (int i = first; i <= last; ++i)
    if (!is_future[i]) return i;
  return last;
}

namespace {

template <typename Item>
int latest_of(const std::vector<Item>& items, double t, FramePreference prefer) {
  std::vector<double> times;
  std::vector<bool> future;
  times.reserve(items.size());
  for (const auto& item : items) {
    times.push_back(item.time);
    future.push_back(item.is_future);
  }
  return latest_index(times, future, t, prefer);
}

}  // namespace

VisibleAt visible_at(const Scene4D& scene, double t, FramePreference prefer, double instance_hold) {
  VisibleAt v;
  v.camera = latest_of(scene.cameras, t, prefer);
  v.dynamic_frame = latest_of(scene.dynamic_frames, t, prefer);
  if (v.camera >= 0) {
    v.is_future = scene.cameras[v.camera].is_future;
    v.predicted_from = scene.cameras[v.camera].predicted_from;
  } else if (v.dynamic_frame >= 0) {
    v.is_future = scene.dynamic_frames[v.dynamic_frame].is_future;
    v.predicted_from = scene.dynamic_frames[v.dynamic_frame].predicted_from;
  }
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const auto& inst = scene.instances[i];
    if (inst.times.empty() || t > inst.times.back() + instance_hold + kTimeEpsilon) continue;
    std::vector<bool> future = inst.is_future;
    future.resize(inst.times.size(), false);
    const int pose = latest_index(inst.times, future, t, prefer);
    if (pose >= 0) v.instances.push_back({static_cast<int>(i), pose, future[pose]});
  }
  return v;
}

double median_spacing(const std::vector<double>& times) {
  std::vector<double> gaps;
  double last = 0;
  bool first = true;
  for (double t : times) {
    if (!first && t - last <= kTimeEpsilon) continue;
    if (!first) gaps.push_back(t - last);
    last = t;
    first = false;
  }
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

double frame_period(const Scene4D& scene) {
  std::vector<double> times;
  for (const auto& c : scene.cameras) times.push_back(c.time);
  if (times.empty())
    for (const auto& f : scene.dynamic_frames) times.push_back(f.time);
  std::sort(times.begin(), times.end());
  return median_spacing(times);
}

}  // namespace lfg
