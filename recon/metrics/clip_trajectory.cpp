#include "recon/metrics/clip_trajectory.h"

#include <algorithm>
#include <map>

#include "recon/fusion/fuse.h"

namespace lfg::metrics {
namespace {

struct Candidate {
  int window;
  TrajectoryFrame frame;
};

// Keeps, per frame_index, the candidate of the lowest window; returns them by time.
std::vector<TrajectoryFrame> first_per_frame(const std::vector<Candidate>& candidates) {
  std::map<int, const Candidate*> first;
  for (const Candidate& c : candidates) {
    auto [it, inserted] = first.emplace(c.frame.frame_index, &c);
    if (!inserted && c.window < it->second->window) it->second = &c;
  }
  std::vector<TrajectoryFrame> out;
  for (const auto& [index, c] : first) out.push_back(c->frame);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return out;
}

}  // namespace

std::vector<TrajectoryFrame> scene_trajectory(const Scene4D& scene) {
  std::vector<Candidate> candidates;
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future) candidates.push_back({c.window, {c.frame_index, c.time, c.cam_to_world.cast<double>()}});
  return first_per_frame(candidates);
}

std::vector<TrajectoryFrame> chained_trajectory(const Prediction& prediction, const fusion::FilterOptions& filter,
                                                const fusion::ChainOptions& chain) {
  fusion::validate_prediction(prediction);  // chaining reads every map: sizes first
  const fusion::ChainResult chained = fusion::chain_windows(prediction, filter, chain);
  std::vector<Candidate> candidates;
  for (const PredictedFrame& f : prediction.frames)
    if (!f.is_future) {
      const Eigen::Matrix4f pose = chained.window_to_world[f.window].apply_to_pose(f.cam_to_world);
      candidates.push_back({f.window, {f.frame_index, f.time, pose.cast<double>()}});
    }
  return first_per_frame(candidates);
}

}  // namespace lfg::metrics
