// The object tracker (recon/fusion/object_tracker.h) on a box driving straight on: each observed
// pose is the box's motion, and a frame where only a sliver of it is seen (too few points for ICP to
// pair) leaves the object where its visible centroid moved, not at the world's origin; and a car whose
// optical-flow identity is lost for a frame and comes back as a new one stays one object, unless
// the newcomer is of another colour.
#include <gtest/gtest.h>

#include "recon/fusion/object_tracker.h"

namespace lfg::fusion {
namespace {

// A car-sized box of points (1.8 x 1.5 x 4 m, a point every 0.2 m) with its near corner at CORNER.
ObservedObject box_at(const Eigen::Vector3f& corner, int identity, std::array<uint8_t, 3> rgb = {200, 0, 0}) {
  ObservedObject o;
  for (float x = 0; x <= 1.8f; x += 0.2f)
    for (float y = 0; y <= 1.5f; y += 0.25f)
      for (float z = 0; z <= 4.0f; z += 0.2f) o.points.push_back(corner + Eigen::Vector3f(x, y, z), rgb, 1, 0.9f);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const auto& p : o.points.position) sum += p;
  o.centroid = sum / static_cast<float>(o.points.size());
  for (const auto& p : o.points.position) o.radius = std::max(o.radius, (p - o.centroid).norm());
  o.label = 1;
  o.identity = identity;
  return o;
}

TEST(ObjectTracker, ASliverTooSmallToFitKeepsTheObjectWhereItsCentroidMoved) {
  ObjectTracker tracker(0.1f, {});
  const Eigen::Vector3f start(3, 0.5f, 20), step(0, 0, 1.5f);  // 15 m/s at 10 Hz
  for (int k = 0; k < 6; ++k) {
    ObservedObject seen = box_at(start + k * step, 7);
    if (k == 3) {  // two points of its rear edge only
      ObservedObject sliver;
      sliver.points.push_back(seen.points.position[0], {200, 0, 0}, 1, 0.9f);
      sliver.points.push_back(seen.points.position[1], {200, 0, 0}, 1, 0.9f);
      sliver.centroid = 0.5f * (seen.points.position[0] + seen.points.position[1]);
      sliver.radius = 0.1f;
      sliver.label = 1;
      sliver.identity = 7;
      seen = sliver;
    }
    const std::vector<int> track = tracker.add_frame(k, 0.1 * k, {seen});
    ASSERT_EQ(track, std::vector<int>{0}) << "frame " << k;
  }
  std::vector<int> instance_of_track;
  const std::vector<DynamicInstance> objects = tracker.instances(instance_of_track);
  ASSERT_EQ(objects.size(), 1u);
  const DynamicInstance& car = objects[0];
  ASSERT_EQ(car.object_to_world.size(), 6u);
  // The object frame is world-aligned at the first centroid: the box's motion is its origin's.
  const Eigen::Vector3f origin = car.object_to_world[0].topRightCorner<3, 1>();
  const float half_diagonal = 0.5f * Eigen::Vector3f(1.8f, 1.5f, 4).norm();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3f moved = car.object_to_world[k].topRightCorner<3, 1>() - origin;
    if (k == 3)  // the sliver's centroid is not the box's: off by at most half the box, far from the origin
      EXPECT_LT((moved - k * step).norm(), half_diagonal) << moved.transpose();
    else
      EXPECT_LT((moved - k * step).norm(), 0.05f) << "frame " << k << ": " << moved.transpose();
  }
}

// A red car driving on at 15 m/s whose identity changes after frame 2 and is not seen in frame 3 (what
// the geometric motion gives when the segmenter loses the car's outline for a frame): SWITCHED_RGB is
// the colour of what turns up in frame 4 where the car would be.
std::vector<DynamicInstance> car_lost_for_a_frame(std::array<uint8_t, 3> switched_rgb) {
  ObjectTracker tracker(0.1f, {});
  const Eigen::Vector3f start(3, 0.5f, 20), step(0, 0, 1.5f);
  for (int k = 0; k < 7; ++k) {
    if (k == 3) continue;
    const bool before = k < 3;
    tracker.add_frame(k, 0.1 * k, {box_at(start + k * step, before ? 7 : 8, before ? std::array<uint8_t, 3>{200, 0, 0} : switched_rgb)});
  }
  std::vector<int> instance_of_track;
  return tracker.instances(instance_of_track);
}

TEST(ObjectTracker, ANewIdentityWhereALostCarWouldBeContinuesItsTrack) {
  const std::vector<DynamicInstance> objects = car_lost_for_a_frame({190, 10, 5});
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].frame_index, (std::vector<int>{0, 1, 2, 4, 5, 6}));
  const Eigen::Vector3f origin = objects[0].object_to_world[0].topRightCorner<3, 1>();
  const Eigen::Vector3f last = objects[0].object_to_world.back().topRightCorner<3, 1>();
  EXPECT_LT((last - origin - Eigen::Vector3f(0, 0, 9)).norm(), 0.05f) << (last - origin).transpose();
}

TEST(ObjectTracker, ANewcomerOfAnotherColourIsAnotherObject) {
  const std::vector<DynamicInstance> objects = car_lost_for_a_frame({120, 120, 120});
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].frame_index, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(objects[1].frame_index, (std::vector<int>{4, 5, 6}));
}

}  // namespace
}  // namespace lfg::fusion
