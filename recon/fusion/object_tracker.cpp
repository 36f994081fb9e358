#include "recon/fusion/object_tracker.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "recon/fusion/point_index.h"
#include "recon/fusion/sim3.h"
#include "recon/fusion/voxel_grid.h"

namespace lfg::fusion {

struct ObjectTracker::Track {
  explicit Track(float voxel) : model(voxel) {}
  VoxelGrid model;                        // object frame
  std::unique_ptr<PointIndex> index;      // over the model's points
  std::vector<double> times;
  std::vector<int> frame_index;
  std::vector<Eigen::Matrix4f> poses;     // object to world
  std::vector<PredictedPose> predicted_poses;  // from predicted frames, not part of the track's keys
  Eigen::Vector3f last_centroid = Eigen::Vector3f::Zero(), velocity = Eigen::Vector3f::Zero();
  double last_time = 0;
  float radius = 0;
  int missed = 0;
  int identity = -1;  // ObservedObject::identity of its clusters (the latest); -1: matched by the gate
  std::array<int, 7> votes{};
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // mean RGB of its latest cluster

  Eigen::Vector3f predicted(double t) const { return last_centroid + velocity * static_cast<float>(t - last_time); }
  void integrate(const PointCloud& world, const Eigen::Matrix4f& object_to_world) {
    const Eigen::Matrix4f inv = object_to_world.inverse();
    model.begin_frame();
    for (size_t i = 0; i < world.size(); ++i) {
      const Eigen::Vector3f p = inv.topLeftCorner<3, 3>() * world.position[i] + inv.topRightCorner<3, 1>();
      model.add(p.data(), world.color[i].data(), world.label[i], world.confidence[i]);
    }
    index = std::make_unique<PointIndex>(model.to_cloud().position);
  }
};

namespace {

Eigen::Vector3f mean_colour(const PointCloud& points) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const auto& c : points.color) sum += Eigen::Vector3f(c[0], c[1], c[2]);
  return points.size() ? Eigen::Vector3f(sum / static_cast<float>(points.size())) : sum;
}

uint8_t majority(const std::array<int, 7>& votes) {
  return static_cast<uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

}  // namespace

float ObjectTracker::gate(const Track& tr, const ObservedObject& obj) const {
  const float reach = tr.times.size() < 2 ? options_.first_step_voxels * voxel_size_ : 0.0f;
  return options_.gate_radii * std::max(tr.radius, obj.radius) + voxel_size_ + reach;
}

ObjectTracker::ObjectTracker(float voxel_size, const ObjectTrackOptions& options)
    : voxel_size_(voxel_size), options_(options) {}
ObjectTracker::~ObjectTracker() = default;

Eigen::Matrix4f ObjectTracker::fit_pose(const Track& track, const PointCloud& points, const Eigen::Matrix4f& initial,
                                        float& cost) const {
  Sim3 pose = Sim3::from_matrix(initial);
  pose.scale = 1;
  const size_t step = std::max<size_t>(1, points.size() / std::max(options_.icp_points, 1));
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<float> d2;
  cost = std::numeric_limits<float>::max();
  for (int it = 0; it < options_.icp_iterations; ++it) {
    const Sim3 inv = pose.inverse();
    src.clear();
    dst.clear();
    d2.clear();
    for (size_t i = 0; i < points.size(); i += step) {
      const Eigen::Vector3d q = points.position[i].cast<double>();
      uint32_t j;
      float dist2;
      if (!track.index->nearest(inv(q).cast<float>(), j, dist2)) break;
      src.push_back(track.index->points()[j].cast<double>());
      dst.push_back(q);
      d2.push_back(dist2);
    }
    if (src.size() < 3) break;
    // Reject pairs far beyond the typical distance (parts the model has not seen yet).
    std::vector<float> sorted = d2;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float limit = std::max(9.0f * sorted[sorted.size() / 2], 4.0f * voxel_size_ * voxel_size_);
    const size_t trimmed = std::max<size_t>(1, sorted.size() * 7 / 10);
    std::nth_element(sorted.begin(), sorted.begin() + (trimmed - 1), sorted.end());
    double sum = 0;
    for (size_t k = 0; k < trimmed; ++k) sum += sorted[k];
    cost = static_cast<float>(sum / trimmed);
    std::vector<double> w(src.size());
    for (size_t k = 0; k < src.size(); ++k) w[k] = d2[k] <= limit ? 1.0 : 0.0;
    Sim3 next;
    if (!umeyama(src, dst, &w, false, next)) break;
    const double change = (next.translation - pose.translation).norm() + (next.rotation - pose.rotation).norm();
    pose = next;
    if (change < 1e-6 * voxel_size_) break;
  }
  return pose.matrix();
}

std::vector<int> ObjectTracker::add_frame(int frame_index, double time, const std::vector<ObservedObject>& objects) {
  // Greedy assignment by distance to each live track's predicted centroid.
  struct Pair { float cost; int track, object; };
  std::vector<Pair> pairs;
  std::vector<int> track_of(objects.size(), -1);
  std::vector<bool> taken(tracks_.size(), false);
  for (size_t o = 0; o < objects.size(); ++o)
    for (size_t t = 0; t < tracks_.size() && objects[o].identity >= 0; ++t)
      if (tracks_[t]->identity == objects[o].identity && !taken[t]) {
        track_of[o] = static_cast<int>(t);
        taken[t] = true;
        break;
      }
  // Identities new in this frame may continue identity tracks lost for a while (those not taken above:
  // nothing of theirs is seen in this frame); clusters without an identity pair with the tracks matched
  // by the gate.
  std::vector<Eigen::Vector3f> colours;
  for (const ObservedObject& obj : objects) colours.push_back(mean_colour(obj.points));
  std::vector<Pair> continued;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = *tracks_[t];
    if (tr.missed > options_.max_missed || taken[t]) continue;
    for (size_t o = 0; o < objects.size(); ++o) {
      const ObservedObject& obj = objects[o];
      if ((obj.identity >= 0) != (tr.identity >= 0) || track_of[o] >= 0) continue;
      const float d = (tr.predicted(time) - obj.centroid).norm();
      if (d >= gate(tr, obj)) continue;
      if (tr.identity < 0) {
        pairs.push_back({d, static_cast<int>(t), static_cast<int>(o)});
      } else if (obj.label == majority(tr.votes) &&
                 (colours[o] - tr.colour).cwiseAbs().maxCoeff() <= options_.continue_colour) {
        continued.push_back({d, static_cast<int>(t), static_cast<int>(o)});
      }
    }
  }
  auto assign = [&](std::vector<Pair>& candidates) {
    std::sort(candidates.begin(), candidates.end(), [](const Pair& a, const Pair& b) { return a.cost < b.cost; });
    for (const Pair& p : candidates)
      if (!taken[p.track] && track_of[p.object] < 0) {
        taken[p.track] = true;
        track_of[p.object] = p.track;
      }
  };
  assign(continued);
  assign(pairs);
  for (size_t t = 0; t < tracks_.size(); ++t)
    if (!taken[t]) ++tracks_[t]->missed;

  for (size_t o = 0; o < objects.size(); ++o) {
    const ObservedObject& obj = objects[o];
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    if (track_of[o] < 0) {  // a new object: its frame is world-aligned at the first centroid
      track_of[o] = static_cast<int>(tracks_.size());
      tracks_.push_back(std::make_unique<Track>(voxel_size_));
      tracks_.back()->identity = obj.identity;
      pose.topRightCorner<3, 1>() = obj.centroid;
    } else {
      // Two starts, the better fit wins: the shift of the visible centroid (misleading while an
      // object comes out from behind an occluder) and constant velocity of the object's origin.
      const Track& tr = *tracks_[track_of[o]];
      std::vector<Eigen::Matrix4f> starts(1, tr.poses.back());
      starts[0].topRightCorner<3, 1>() += obj.centroid - tr.last_centroid;
      if (tr.poses.size() >= 2) {
        const size_t m = tr.poses.size();
        const float ratio = static_cast<float>((time - tr.times[m - 1]) / std::max(tr.times[m - 1] - tr.times[m - 2], 1e-9));
        starts.push_back(tr.poses.back());
        starts.back().topRightCorner<3, 1>() +=
            ratio * (tr.poses[m - 1].topRightCorner<3, 1>() - tr.poses[m - 2].topRightCorner<3, 1>());
      }
      // A fit counts only where it leaves the object within its gate of the visible centroid's shift.
      // Without that rule, a cluster too small to pair (ICP gives up, its cost unset) kept the identity
      // pose: the object jumped to the world's origin, and its next start followed it there (the
      // highway's geometric tracks ended at the origin at up to 1,900 m/s). The shift itself is the
      // fallback.
      pose = starts[0];
      const float gate = options_.gate_radii * std::max(tr.radius, obj.radius) + voxel_size_;
      float best = std::numeric_limits<float>::max();
      for (const auto& start : starts) {
        float cost;
        const Eigen::Matrix4f fitted = fit_pose(tr, obj.points, start, cost);
        const float moved = (fitted.topRightCorner<3, 1>() - starts[0].topRightCorner<3, 1>()).norm();
        if (cost < best && moved <= gate) {
          best = cost;
          pose = fitted;
        }
      }
    }
    Track& tr = *tracks_[track_of[o]];
    if (!tr.times.empty() && time > tr.last_time)
      tr.velocity = (obj.centroid - tr.last_centroid) / static_cast<float>(time - tr.last_time);
    tr.times.push_back(time);
    tr.frame_index.push_back(frame_index);
    tr.poses.push_back(pose);
    tr.last_centroid = obj.centroid;
    tr.last_time = time;
    tr.radius = obj.radius;
    tr.missed = 0;
    tr.identity = obj.identity;
    tr.colour = colours[o];
    if (obj.label < tr.votes.size()) ++tr.votes[obj.label];
    tr.integrate(obj.points, pose);
  }
  return track_of;
}

int ObjectTracker::match(const Eigen::Vector3f& centroid, float radius, double time) const {
  int best = -1;
  float best_d = std::numeric_limits<float>::max();
  for (size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = *tracks_[t];
    if (static_cast<int>(tr.times.size()) < options_.min_frames) continue;
    const size_t k = static_cast<size_t>(std::lower_bound(tr.times.begin(), tr.times.end(), time) - tr.times.begin());
    const size_t key = std::min(k, tr.times.size() - 1);
    // Position at the nearest key, extrapolated at the track's last velocity beyond its end.
    Eigen::Vector3f at = tr.poses[key].topRightCorner<3, 1>();
    if (time > tr.times.back()) at += tr.velocity * static_cast<float>(time - tr.times.back());
    const Eigen::Vector3f offset = tr.last_centroid - tr.poses.back().topRightCorner<3, 1>();
    const float d = (at + offset - centroid).norm();
    if (d < options_.gate_radii * std::max(tr.radius, radius) + voxel_size_ && d < best_d) {
      best_d = d;
      best = static_cast<int>(t);
    }
  }
  return best;
}

Eigen::Matrix4f ObjectTracker::pose_at(const Track& tr, double time) const {
  const size_t hi = static_cast<size_t>(std::lower_bound(tr.times.begin(), tr.times.end(), time) - tr.times.begin());
  if (hi == tr.times.size()) {
    Eigen::Matrix4f m = tr.poses.back();
    m.topRightCorner<3, 1>() += tr.velocity * static_cast<float>(time - tr.times.back());
    return m;
  }
  if (hi == 0 || tr.times[hi] == time) return tr.poses[hi];
  const size_t lo = hi - 1;
  const float f = static_cast<float>((time - tr.times[lo]) / (tr.times[hi] - tr.times[lo]));
  Eigen::Matrix4f m = tr.poses[f < 0.5f ? lo : hi];
  m.topRightCorner<3, 1>() = (1 - f) * tr.poses[lo].topRightCorner<3, 1>() + f * tr.poses[hi].topRightCorner<3, 1>();
  return m;
}

void ObjectTracker::add_predicted(int track, int frame_index, double time, int predicted_from, const ObservedObject& object) {
  Track& tr = *tracks_.at(static_cast<size_t>(track));
  if (!tr.index || object.points.empty()) return;
  float cost;
  const Eigen::Matrix4f pose = fit_pose(tr, object.points, pose_at(tr, time), cost);
  tr.predicted_poses.push_back({time, frame_index, predicted_from, pose});
}

std::vector<DynamicInstance> ObjectTracker::instances(std::vector<int>& instance_of_track) const {
  std::vector<DynamicInstance> out;
  instance_of_track.assign(tracks_.size(), -1);
  for (size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = *tracks_[t];
    if (static_cast<int>(tr.times.size()) < options_.min_frames) continue;
    instance_of_track[t] = static_cast<int>(out.size());
    DynamicInstance inst;
    inst.id = static_cast<int>(out.size());
    inst.label = majority(tr.votes);
    inst.points = tr.model.to_cloud();
    inst.times = tr.times;
    inst.frame_index = tr.frame_index;
    inst.object_to_world = tr.poses;
    inst.is_future.assign(tr.times.size(), false);
    inst.predicted = tr.predicted_poses;
    std::stable_sort(inst.predicted.begin(), inst.predicted.end(), [](const PredictedPose& a, const PredictedPose& b) {
      return std::make_pair(a.time, a.predicted_from) < std::make_pair(b.time, b.predicted_from);
    });
    out.push_back(std::move(inst));
  }
  return out;
}

}  // namespace lfg::fusion
