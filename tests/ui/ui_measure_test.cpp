// The measuring tool against a hand-made metric street with known answers (tests/ui/ui_metric_street.h):
// a road rising 5 % ahead, cameras riding level along it, a sign post beside it and a car that speeds
// up from 36 to 72 km/h.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "recon/instance_track.h"
#include "ui/measure.h"
#include "ui/measure_tool.h"
#include "ui/ruler.h"
#include "tests/ui/ui_metric_street.h"

namespace lfg::ui {
namespace {

using test::kCameraHeight;
using test::kGrade;
using test::kSlope;
using test::metric_street;
using test::road_y;


TEST(UiMeasure, TheSceneIsUpWhereItsCamerasAreUp) {
  const Scene4D scene = metric_street();
  EXPECT_TRUE(scene_up(scene).isApprox(Eigen::Vector3f(0, -1, 0)));
  Scene4D tilted = scene;
  for (auto& cam : tilted.cameras) cam.cam_to_world.topLeftCorner<3, 3>() = Eigen::Matrix3f(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE(scene_up(tilted).isApprox(Eigen::Vector3f(std::sin(0.3f), -std::cos(0.3f), 0), 1e-5f));
  EXPECT_TRUE(scene_up(Scene4D{}).isApprox(Eigen::Vector3f(0, -1, 0)));
}

TEST(UiMeasure, TheRoadUnderAPointIsItsSlopedPlane) {
  const Scene4D scene = metric_street();
  const Eigen::Vector3f up = scene_up(scene);
  // Under the sign post, where the mislabelled car points are: the plane is the road's, not theirs.
  const auto road = road_under(scene, {4, road_y(20) - 2, 20}, up);
  ASSERT_TRUE(road);
  const Eigen::Vector3f normal = Eigen::Vector3f(0, -1, -kGrade).normalized();
  EXPECT_TRUE(road->normal.isApprox(normal, 1e-4f)) << road->normal.transpose();
  EXPECT_NEAR(height_above(*road, {4, road_y(20) - 2, 20}), 2 / kSlope, 1e-4);
  EXPECT_NEAR(height_above(*road, {0, road_y(10), 10}), 0, 1e-4);
  EXPECT_NEAR(height_above(*road, {0, road_y(10) + 0.5f, 10}), -0.5 / kSlope, 1e-4);  // below it
  EXPECT_GE(road->support, 190);  // 200 nearest less the six car points
  EXPECT_LT(road->radius, 4.5f);  // the nearest 200 of a 0.5 m grid lie within about 4 m
  const Eigen::Vector3f foot = foot_on(*road, {4, road_y(20) - 2, 20});
  EXPECT_NEAR(height_above(*road, foot), 0, 1e-5);
  // Every camera rides 1.5 m above the road straight up: 1.5 / kSlope across the sloped plane.
  for (const SceneCamera& cam : scene.cameras) {
    const Eigen::Vector3f c = cam.cam_to_world.topRightCorner<3, 1>();
    const auto under = road_under(scene, c, up);
    ASSERT_TRUE(under);
    EXPECT_NEAR(height_above(*under, c), kCameraHeight / kSlope, 1e-3) << "camera " << cam.frame_index;
  }
}

// A fused real road is layers of points from frames whose depths disagree: here a dense 5 cm grid whose
// heights scatter by up to 30 cm. Over its 200 nearest points (a disc 0.4 m across) the plane tilts with
// that noise (on the highway's fused road such patches tilted 24-88 degrees); over the 50 voxels (2.5 m)
// the fit reaches it is level and 1.5 m below the camera.
TEST(UiMeasure, ANoisyRoadIsFittedOverMetresNotOverItsNearestPoints) {
  Scene4D scene;
  scene.metres_per_unit = 1;
  scene.voxel_size = 0.05f;
  std::mt19937 random(7);
  std::uniform_real_distribution<float> noise(-0.3f, 0.3f);
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) scene.static_cloud.push_back({-5 + 0.05f * i, 1.5f + noise(random), 0.05f * j}, {9, 9, 9}, 0, 1);
  const Eigen::Vector3f up(0, -1, 0), camera(0, 0, 5);
  const auto tilt_deg = [&](const RoadPatch& r) { return std::acos(std::min(1.0f, r.normal.dot(up))) * 180 / 3.14159f; };
  const auto road = road_under(scene, camera, up);
  ASSERT_TRUE(road);
  EXPECT_LT(tilt_deg(*road), 1);
  EXPECT_NEAR(height_above(*road, camera), 1.5, 0.01);
  EXPECT_GT(road->radius, 2.4f);
  RoadFitOptions nearest_only;
  nearest_only.radius_voxels = 0;
  const auto small = road_under(scene, camera, up, nearest_only);
  ASSERT_TRUE(small);
  EXPECT_GT(tilt_deg(*small), 10);
}

TEST(UiMeasure, NoRoadWithoutRoadPointsOrWhenTheyStandUpright) {
  Scene4D scene = metric_street();
  for (auto& label : scene.static_cloud.label) label = label == 0 ? 6 : label;  // no road class anywhere
  EXPECT_FALSE(road_under(scene, {0, 0, 10}, scene_up(scene)));
  EXPECT_FALSE(measure_to_road(scene, {{0, 0, 10}, 0, -1}));
  Scene4D wall;  // a wall labelled road
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) wall.static_cloud.push_back({0.2f * i, -0.2f * j, 5}, {9, 9, 9}, 0, 1);
  EXPECT_FALSE(road_under(wall, {1, -1, 4}, scene_up(wall)));
}

TEST(UiMeasure, TwoPointsOnTheRoadTwelveMetresApart) {
  const Scene4D scene = metric_street();
  const Measurement m = measure_between(scene, {{0, road_y(10), 10}, 0.2, -1}, {{0, road_y(22), 22}, 0.2, -1});
  EXPECT_EQ(m.kind, MeasureKind::TwoPoints);
  EXPECT_NEAR(m.distance, 12 * kSlope, 1e-4);
  EXPECT_NEAR(m.along_ground, 12, 1e-4);
  EXPECT_NEAR(m.rise, 12 * kGrade, 1e-4);
  EXPECT_FALSE(m.speed_a);
  EXPECT_FALSE(m.speed_b);
  EXPECT_FALSE(m.pace) << "picked at one time: no pace";
  const Measurement later = measure_between(scene, {{0, road_y(10), 10}, 0.2, -1}, {{0, road_y(22), 22}, 0.7, -1});
  EXPECT_FALSE(later.pace) << "two static points picked at different times: no pace either";
  EXPECT_EQ(measurement_label(m, scene), "12.0 m");
  EXPECT_EQ(measurement_text(m, scene), "12.0 m: 12.0 m along the ground, rise 0.60 m");
  // The model's own units: the same numbers, said in units.
  Scene4D unitless = scene;
  unitless.metres_per_unit = 0;
  EXPECT_EQ(measurement_text(m, unitless), "12.0 units: 12.0 units along the ground, rise 0.60 units");
  // A scene whose unit is half a metre reads half the metres.
  Scene4D halves = scene;
  halves.metres_per_unit = 0.5;
  EXPECT_EQ(measurement_label(m, halves), "6.01 m");
}

TEST(UiMeasure, ThePostIsTwoMetresAboveTheRoad) {
  const Scene4D scene = metric_street();
  const auto m = measure_to_road(scene, {{4, road_y(20) - 2, 20}, 0, -1});
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, MeasureKind::PointToRoad);
  EXPECT_NEAR(m->rise, 2 / kSlope, 1e-4);
  EXPECT_NEAR(m->distance, 2 / kSlope, 1e-4);
  EXPECT_NEAR((m->b.position - m->a.position).norm(), 2 / kSlope, 1e-4);
  EXPECT_EQ(measurement_label(*m, scene), "2.00 m above the road");
}

TEST(UiMeasure, TheCarsSpeedWhereItWasPickedAndBetweenTwoPicks) {
  const Scene4D scene = metric_street();
  const InstanceTrack track = instance_track(scene.instances[0]);
  // From its track: 10 m/s (36 km/h) in its first half second, 20 m/s after (along the slope: x kSlope).
  EXPECT_NEAR(*speed_at(track, 0.25), 10 * kSlope, 1e-3);
  EXPECT_NEAR(*speed_at(track, 0.75), 20 * kSlope, 1e-3);
  EXPECT_NEAR(*speed_at(track, -1), 10 * kSlope, 1e-3) << "before the track: its first step";
  EXPECT_NEAR(*speed_at(track, 9), 20 * kSlope, 1e-3) << "after the track: its last step";
  EXPECT_NEAR(track.speed, 15 * kSlope, 1e-3) << "the mean is neither";
  DynamicInstance parked;
  parked.times = {0};
  parked.object_to_world = {Eigen::Matrix4f::Identity()};
  EXPECT_FALSE(speed_at(instance_track(parked), 0)) << "one pose: no speed";

  // The car's roof clicked at 0.2 s and again at 0.4 s (its origin then at z = 4 and 6): 2 m in 0.2 s.
  const Eigen::Vector3f roof(0, -test::kRoofHeight, 0);
  const MeasureEnd early{scene.instances[0].object_to_world[2].topRightCorner<3, 1>() + roof, 0.2, 0, true};
  const MeasureEnd late{scene.instances[0].object_to_world[4].topRightCorner<3, 1>() + roof, 0.4, 0, true};
  const Measurement m = measure_between(scene, early, late);
  ASSERT_TRUE(m.speed_a);
  ASSERT_TRUE(m.pace);
  EXPECT_NEAR(*m.speed_a, 10 * kSlope, 1e-3);
  EXPECT_NEAR(*m.pace, 10 * kSlope, 1e-3);
  EXPECT_EQ(measurement_text(m, scene),
            "2.00 m: 2.00 m along the ground, rise 0.10 m; object 0 at 36.0 km/h (0.20 s); object 0 at 36.0 km/h "
            "(0.40 s); 0.20 s apart: 36.0 km/h");
  // From before the speed-up to after it: each end says its own speed.
  const MeasureEnd after{scene.instances[0].object_to_world[8].topRightCorner<3, 1>() + roof, 0.8, 0, true};
  const Measurement across = measure_between(scene, early, after);
  EXPECT_NEAR(*across.speed_b, 20 * kSlope, 1e-3);
  EXPECT_NEAR(*across.pace, (13 - 4) * kSlope / 0.6, 1e-3);
  // Later, at 72 km/h; and its height above the road from its roof.
  const MeasureEnd fast{scene.instances[0].object_to_world[7].topRightCorner<3, 1>() + roof, 0.7, 0, true};
  const auto height = measure_to_road(scene, fast);
  ASSERT_TRUE(height);
  EXPECT_NEAR(*height->speed_a, 20 * kSlope, 1e-3);
  EXPECT_NEAR(height->rise, 1.4 / kSlope, 1e-3);
  EXPECT_EQ(measurement_text(*height, scene), "1.40 m above the road; object 0 at 72.1 km/h");
}

TEST(UiMeasure, TheToolPairsClicksAndMeasuresToTheRoadAtOnce) {
  const Scene4D scene = metric_street();
  MeasureTool tool;
  const uint64_t g0 = tool.generation();
  EXPECT_TRUE(tool.pick(scene, {{0, road_y(10), 10}, 0, -1}));
  ASSERT_TRUE(tool.pending());
  EXPECT_TRUE(tool.measurements().empty());
  EXPECT_NE(tool.generation(), g0) << "the waiting end is drawn";
  EXPECT_TRUE(tool.pick(scene, {{0, road_y(22), 22}, 0, -1}));
  EXPECT_FALSE(tool.pending());
  ASSERT_EQ(tool.measurements().size(), 1u);
  EXPECT_NEAR(tool.measurements()[0].distance, 12 * kSlope, 1e-4);
  EXPECT_EQ(tool.note(), "12.0 m");
  tool.kind = MeasureKind::PointToRoad;
  EXPECT_TRUE(tool.pick(scene, {{4, road_y(20) - 2, 20}, 0, -1}));
  ASSERT_EQ(tool.measurements().size(), 2u);
  EXPECT_EQ(tool.note(), "2.00 m above the road");
  Scene4D roadless = scene;
  roadless.static_cloud.clear();
  EXPECT_FALSE(tool.pick(roadless, {{0, 0, 10}, 0, -1}));
  EXPECT_EQ(tool.measurements().size(), 2u);
  EXPECT_NE(tool.note().find("no road"), std::string::npos);
  const uint64_t g1 = tool.generation();
  tool.remove(0);
  ASSERT_EQ(tool.measurements().size(), 1u);
  EXPECT_EQ(tool.measurements()[0].kind, MeasureKind::PointToRoad);
  EXPECT_NE(tool.generation(), g1);
  tool.remove(5);  // no such measurement: nothing happens
  EXPECT_EQ(tool.measurements().size(), 1u);
  tool.clear();
  EXPECT_TRUE(tool.measurements().empty());
  EXPECT_TRUE(tool.note().empty());
}

TEST(UiRuler, StepsAreRoundAndAtMostTwentyToARuler) {
  EXPECT_DOUBLE_EQ(ruler_step(12), 1);
  EXPECT_DOUBLE_EQ(ruler_step(20), 1);
  EXPECT_DOUBLE_EQ(ruler_step(21), 2);
  EXPECT_DOUBLE_EQ(ruler_step(1.5), 0.1);
  EXPECT_DOUBLE_EQ(ruler_step(100), 5);
  EXPECT_DOUBLE_EQ(ruler_step(0), 0);
}

TEST(UiRuler, ATwelveMetreRulerHasATickEveryMetreAcrossTheRoad) {
  const Scene4D scene = metric_street();
  const Eigen::Vector3f up = scene_up(scene);
  MeasureTool tool;
  const Eigen::Vector3f a(0, road_y(10), 10), b(0, road_y(10), 22);  // level, 12 m
  tool.pick(scene, {a, 0, -1});
  render::LineLayer waiting;
  add_rulers(tool, scene, up, 0.1f, waiting);
  EXPECT_EQ(waiting.positions.size(), 6u) << "the waiting end: a star of three segments";
  tool.pick(scene, {b, 0, -1});
  render::LineLayer lines;
  add_rulers(tool, scene, up, 0.1f, lines);
  // The ruler, 11 ticks between its ends, and one at each end.
  ASSERT_EQ(lines.positions.size(), 2u * (1 + 11 + 2));
  ASSERT_EQ(lines.colors.size(), lines.positions.size());
  EXPECT_EQ(lines.colors[0], kRulerColor);
  EXPECT_TRUE(lines.positions[0].isApprox(a));
  EXPECT_TRUE(lines.positions[1].isApprox(b));
  for (int k = 1; k <= 11; ++k) {
    const Eigen::Vector3f p = lines.positions[2 * k], q = lines.positions[2 * k + 1];
    EXPECT_TRUE(((p + q) / 2).isApprox(a + Eigen::Vector3f(0, 0, float(k)), 1e-5f)) << "tick " << k;
    EXPECT_NEAR(std::abs((q - p).normalized().dot(Eigen::Vector3f::UnitX())), 1, 1e-5) << "across the road, flat";
  }
  // Its words sit over its middle on screen.
  render::Camera camera;
  camera.intrinsics = {100, 100, 80, 60};
  camera.width = 160;
  camera.height = 120;
  const auto labels = ruler_labels(tool, scene, camera);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].text, "12.0 m");
  const Eigen::Vector3f middle = (a + b) / 2;
  EXPECT_NEAR(labels[0].pixel.x(), 80, 1e-3);
  EXPECT_NEAR(labels[0].pixel.y(), 60 + 100 * middle.y() / middle.z(), 1e-3);
  camera.cam_to_world.topLeftCorner<3, 3>() = Eigen::Matrix3f(Eigen::AngleAxisf(3.14159f, Eigen::Vector3f::UnitY()));
  EXPECT_TRUE(ruler_labels(tool, scene, camera).empty()) << "behind the camera: no label";
}

}  // namespace
}  // namespace lfg::ui
