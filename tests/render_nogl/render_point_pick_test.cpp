// The viewer's hover read-out: the point under the cursor among exactly those the 3D picture draws.
#include <gtest/gtest.h>

#include <cmath>

#include "recon/scene_at_time.h"
#include "recon/semantics.h"
#include "render/point_pick.h"

namespace lfg::render {
namespace {

constexpr uint8_t kRoad = 0, kVehicle = 1, kSky = 5;

// Points along the camera's axis at z = 4 (road) and z = 8 (vehicle), one off to the side, a sky
// point in front of them all; a moving point at z = 6 in the frame at t = 0.5 (predicted from 3).
Scene4D scene() {
  Scene4D s;
  s.static_cloud.push_back({0, 0, 8}, {1, 2, 3}, kVehicle, 0.9f, 12, 4);
  s.static_cloud.push_back({0, 0, 4}, {1, 2, 3}, kRoad, 0.6f, 3, 2);
  s.static_cloud.push_back({3, 0, 6}, {1, 2, 3}, kRoad, 0.6f);
  s.static_cloud.push_back({0.01f, 0, 2}, {1, 2, 3}, kSky, 0.9f);
  DynamicFrame f;
  f.frame_index = 5;
  f.time = 0.5;
  f.is_future = true;
  f.predicted_from = 3;
  f.points.push_back({0, 0.02f, 3}, {1, 2, 3}, kVehicle, 0.7f);
  f.instance.push_back(2);
  s.dynamic_frames.push_back(f);
  return s;
}

const Ray kAxis{{0, 0, 0}, {0, 0, 1}};
constexpr float kTolerance = 0.01f;  // radians

TEST(RenderPointPick, TheNearestDrawnPointOnTheRayWinsAndHiddenOnesDoNot) {
  const Scene4D s = scene();
  const SceneScale scale = measure_scene(s);
  LayerOptions o;  // sky hidden by default
  VisibleAt none;
  auto p = pick_point(s, o, none, scale, kAxis, kTolerance);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->label, kRoad);  // the sky point in front is hidden, the road at z = 4 is next
  EXPECT_EQ(p->set, PointSet::Static);
  EXPECT_FLOAT_EQ(p->distance, 4);
  EXPECT_EQ(p->frames, 2);
  EXPECT_EQ(p->observations, 3);
  EXPECT_EQ(p->frame_index, -1);
  o.hidden_classes.reset();  // now the sky point is drawn, and nearest
  EXPECT_EQ(pick_point(s, o, none, scale, kAxis, kTolerance)->label, kSky);
  o = LayerOptions{};
  o.confidence_threshold = 0.7f;  // the road point is filtered: the vehicle behind it shows
  EXPECT_EQ(pick_point(s, o, none, scale, kAxis, kTolerance)->label, kVehicle);
}

TEST(RenderPointPick, MovingPointsCountAtTheirTimeWithTheirFrameAndObject) {
  const Scene4D s = scene();
  const SceneScale scale = measure_scene(s);
  VisibleAt at;
  at.dynamic_frame = 0;
  const auto p = pick_point(s, LayerOptions{}, at, scale, kAxis, kTolerance);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->set, PointSet::Moving);
  EXPECT_EQ(p->frame_index, 5);
  EXPECT_TRUE(p->is_future);
  EXPECT_EQ(p->predicted_from, 3);
  EXPECT_EQ(p->instance, 2);
  LayerOptions observed_only;
  observed_only.frames = FrameFilter::Observed;  // a predicted frame's points are not drawn then
  EXPECT_EQ(pick_point(s, observed_only, at, scale, kAxis, kTolerance)->set, PointSet::Static);
}

TEST(RenderPointPick, NothingBesideTheRayOrBehindIt) {
  const Scene4D s = scene();
  const SceneScale scale = measure_scene(s);
  // 0.3 rad off the axis: the side point at (3, 0, 6) is 0.46 rad away.
  const Eigen::Vector3f dir = Eigen::Vector3f(std::sin(0.3f), 0, std::cos(0.3f));
  EXPECT_FALSE(pick_point(s, LayerOptions{}, VisibleAt{}, scale, {{0, 0, 0}, dir}, kTolerance));
  EXPECT_FALSE(pick_point(s, LayerOptions{}, VisibleAt{}, scale, {{0, 0, 0}, {0, 0, -1}}, kTolerance));
  const Eigen::Vector3f to_side = Eigen::Vector3f(3, 0, 6).normalized();
  const auto side = pick_point(s, LayerOptions{}, VisibleAt{}, scale, {{0, 0, 0}, to_side}, kTolerance);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance, std::sqrt(45.0f), 1e-4);
}

}  // namespace
}  // namespace lfg::render
