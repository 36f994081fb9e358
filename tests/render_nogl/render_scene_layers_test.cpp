// Scene4D -> draw layers: colourings, trajectory colours, boxes, grid.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/color_maps.h"
#include "render/camera_spec.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"

namespace lfg::render {
namespace {

Scene4D small_scene() {
  Scene4D s;
  for (int i = 0; i < 5; ++i) {
    s.static_cloud.push_back({static_cast<float>(i), 1.5f, 5.0f + i}, {10, 20, 30}, static_cast<uint8_t>(i % 7), 0.5f);
    s.predicted_cloud.push_back({static_cast<float>(i), 1.5f, 12.0f}, {40, 50, 60}, 0, 0.5f);
  }
  for (int i = 0; i < 4; ++i) {
    SceneCamera c;
    c.cam_to_world(2, 3) = static_cast<float>(i);
    c.intrinsics = {50, 50, 31.5f, 23.5f};
    c.width = 64;
    c.height = 48;
    c.time = 0.5 * i;
    c.frame_index = i;
    c.is_future = i >= 2;
    c.predicted_from = c.is_future ? 1 : -1;
    s.cameras.push_back(c);
  }
  DynamicInstance car;
  car.label = 1;
  car.points.push_back({-1, -0.5f, -2}, {0, 0, 0}, 1, 1);
  car.points.push_back({1, 0.5f, 2}, {0, 0, 0}, 1, 1);
  for (int k = 0; k < 3; ++k) {
    car.times.push_back(0.5 * k);
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    pose(0, 3) = static_cast<float>(k);
    car.object_to_world.push_back(pose);
    car.is_future.push_back(k == 2);
  }
  s.instances.push_back(car);
  return s;
}

size_t count_color(const LineLayer& lines, const Rgba8& c) {
  return static_cast<size_t>(std::count(lines.colors.begin(), lines.colors.end(), c));
}

TEST(RenderSceneLayers, PointColourings) {
  const Scene4D s = small_scene();
  SceneLayerOptions o;
  o.coloring = PointColoring::Rgb;
  EXPECT_EQ(scene_layers(s, o).points[0].colors[0], (std::array<uint8_t, 3>{10, 20, 30}));
  o.coloring = PointColoring::Semantic;
  EXPECT_EQ(scene_layers(s, o).points[0].colors[1], class_color(1));
  o.coloring = PointColoring::ObservedPredicted;
  const SceneLayers op = scene_layers(s, o);
  ASSERT_EQ(op.points.size(), 2u);  // observed static cloud, then the predicted one
  EXPECT_EQ(op.points[0].colors[0][2], kObservedColor[2]);
  EXPECT_EQ(op.points[1].colors[0][0], kPredictedColor[0]);
  o.coloring = PointColoring::Depth;
  EXPECT_THROW(scene_layers(s, o), Error);  // depth needs a camera
  Camera cam;
  cam.intrinsics = {50, 50, 31.5f, 23.5f};
  cam.width = 64;
  cam.height = 48;
  const auto depth = scene_layers(s, o, &cam).points[0].colors;
  EXPECT_EQ(depth.front(), turbo(0));  // nearest point
  EXPECT_EQ(depth.back(), turbo(1));   // farthest
  EXPECT_EQ(parse_point_coloring("observed-predicted"), PointColoring::ObservedPredicted);
  EXPECT_THROW(parse_point_coloring("nope"), Error);
}

TEST(RenderSceneLayers, TrajectoryBoxAndGrid) {
  const Scene4D s = small_scene();
  SceneLayerOptions o;
  o.frustums = o.grid = o.trails = false;
  o.time = 0.5;
  const SceneLayers l = scene_layers(s, o);
  // Observed polyline 0-1 (one blue segment), predicted branch 1-2-3 (two red), box: 12 edges.
  EXPECT_EQ(count_color(l.lines, kObservedColor), 2u);
  EXPECT_EQ(count_color(l.lines, kPredictedColor), 4u);
  const Rgb8 car = class_color(1);
  EXPECT_EQ(count_color(l.lines, {car[0], car[1], car[2], 255}), 24u);
  // The box is placed with the pose at t = 0.5 (x shifted by 1): its corners span x in [0, 2].
  float lo = 1e9f, hi = -1e9f;
  for (size_t i = 0; i < l.lines.positions.size(); ++i)
    if (l.lines.colors[i] == Rgba8{car[0], car[1], car[2], 255}) {
      lo = std::min(lo, l.lines.positions[i].x());
      hi = std::max(hi, l.lines.positions[i].x());
    }
  EXPECT_FLOAT_EQ(lo, 0);
  EXPECT_FLOAT_EQ(hi, 2);
  o.trajectory = o.boxes = false;
  o.grid = true;
  o.grid_cells = 4;
  const SceneLayers g = scene_layers(s, o);
  EXPECT_EQ(g.lines.positions.size(), 2u * 2 * 5);  // 5 lines each way
  EXPECT_FLOAT_EQ(g.lines.positions[0].y(), ground_height(s));
}

// render draws with the viewer's rule (recon/scene_at_time.h): at a time an observed and a predicted
// camera share, the observed one is current; before the first frame none is.
TEST(RenderSceneLayers, CurrentCameraIsTheViewersRule) {
  Scene4D s = small_scene();
  SceneCamera dup = s.cameras[1];
  dup.is_future = true;
  s.cameras.insert(s.cameras.begin() + 2, dup);  // sorted by (time, is_future)
  const VisibleAt at = visible_at(s, 0.6, FramePreference::Observed, 0);
  EXPECT_EQ(at.camera, 1);
  EXPECT_FALSE(s.cameras[at.camera].is_future);
  EXPECT_EQ(visible_at(s, -1, FramePreference::Observed, 0).camera, -1);
}

// orbit:AZ,EL,Kx orbits at K times the scene's size: the same view of a scene 100x larger is 100x
// farther from its target, where a distance in units would be a sliver of one and fill the other.
TEST(RenderSceneLayers, RelativeOrbitDistanceFollowsTheSceneSize) {
  Scene4D small = small_scene(), large = small_scene();
  for (auto& p : large.static_cloud.position) p *= 100;
  for (auto& c : large.cameras) c.cam_to_world.topRightCorner<3, 1>() *= 100;
  auto eye_to_target = [](const Scene4D& s, const std::string& spec) {
    const CameraChoice c = parse_camera_spec(spec, s, 0.5, 64, 48);
    const Eigen::Vector3f target = s.cameras[1].cam_to_world.topRightCorner<3, 1>();
    return (c.camera.cam_to_world.topRightCorner<3, 1>() - target).norm();
  };
  const float a = eye_to_target(small, "orbit:20,25,1.5x"), b = eye_to_target(large, "orbit:20,25,1.5x");
  EXPECT_NEAR(a, 1.5f * measure_scene(small).extent, 1e-3f * a);
  EXPECT_NEAR(b / a, 100.0f, 0.01f);
  EXPECT_NEAR(eye_to_target(large, "orbit:20,25,7"), 7.0f, 1e-3f);  // units as before
  EXPECT_THROW(parse_camera_spec("orbit:20,25,x", small, 0.5, 64, 48), Error);
  EXPECT_THROW(parse_camera_spec("orbit:20,25,-2x", small, 0.5, 64, 48), Error);
}

}  // namespace
}  // namespace lfg::render
