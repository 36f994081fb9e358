#pragma once
// Moving objects followed through time: each frame's clusters are matched to tracks by predicted
// centroid (constant velocity, gated by the objects' size), and each matched cluster's rigid pose is
// fitted by ICP (nanoflann nearest neighbours + Kabsch/Procrustes) against the object's model, which
// then grows by the cluster's points taken into the object frame. So a car seen over 30 frames is one
// instance with one point set (object frame) and one pose per frame, not 30 blobs. A cluster that
// knows its object already (ObservedObject::identity: the geometric motion's track, followed by
// optical flow through every frame) joins that object's track whatever the gate says: flow sees the
// same car across a window boundary where the chained 3D positions jump. And when flow loses a car
// for a frame or two (its outline flickers, it merges with another car or parts from it), the new
// identity that turns up where the lost one would be now, in its class and colour, continues that
// object: one car, one instance.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "recon/scene.h"

namespace lfg::fusion {

struct ObjectTrackOptions {
  float gate_radii = 2.0f;  // a cluster may join a track within this many object radii of its predicted centroid
  // A track seen once has no velocity yet: its gate widens by this many voxels (40 = 20 % of the median
  // depth at the default voxel fraction), or a car 1.7 m further each frame never gets a second key.
  float first_step_voxels = 40.0f;
  int max_missed = 3;       // frames a track may go unseen before it ends
  int icp_iterations = 25;
  int icp_points = 2000;    // cluster points used per ICP iteration (evenly subsampled)
  int min_frames = 2;       // shorter tracks are not instances
  // A new identity continues a lost one (unseen for at most max_missed frames, of its class) when its
  // centroid lies in the lost one's gate and their mean colours differ by at most this (0-255, the
  // largest channel difference): a red car lost behind a grey one is not continued by the grey one.
  float continue_colour = 40.0f;
};

// One cluster of one frame, in world coordinates.
struct ObservedObject {
  PointCloud points;  // world frame
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  float radius = 0;
  uint8_t label = 6;
  int identity = -1;  // >= 0: the object it is (the same number in every frame), so no gate is asked
};

class ObjectTracker {
 public:
  ObjectTracker(float voxel_size, const ObjectTrackOptions& options);
  ~ObjectTracker();

  // Matches the clusters of one observed frame (frames in increasing time) to tracks, fits their
  // poses and returns the track of each cluster.
  std::vector<int> add_frame(int frame_index, double time, const std::vector<ObservedObject>& objects);
  // The track whose position at `time` (nearest key) lies within the gate of a cluster, or -1.
  int match(const Eigen::Vector3f& centroid, float radius, double time) const;
  // A cluster of a predicted (future) frame matched to `track`: its pose is fitted by ICP against the
  // track's model (which the prediction does not change) from the track's motion at that time, and
  // kept as a predicted pose. Call after every observed frame was added.
  void add_predicted(int track, int frame_index, double time, int predicted_from, const ObservedObject& object);
  // Tracks with at least min_frames frames as instances; instance_of_track maps track -> index or -1.
  std::vector<DynamicInstance> instances(std::vector<int>& instance_of_track) const;

 private:
  struct Track;
  // The track's object-to-world pose at `time`: translation interpolated between its keys (rotation of
  // the nearer key), extrapolated at the last velocity beyond its ends.
  Eigen::Matrix4f pose_at(const Track& track, double time) const;
  // ICP from `initial`; cost = mean squared distance of the closest 70 % of the pairs at the end.
  Eigen::Matrix4f fit_pose(const Track& track, const PointCloud& points, const Eigen::Matrix4f& initial, float& cost) const;
  // How far from its predicted centroid a cluster may lie to be the track's.
  float gate(const Track& track, const ObservedObject& object) const;
  float voxel_size_;
  ObjectTrackOptions options_;
  std::vector<std::unique_ptr<Track>> tracks_;
};

}  // namespace lfg::fusion
