// Scene4D -> draw layers, the one builder of `lfg4d render` and the viewer: colourings and filters,
// trajectory colours, boxes and trails, grid, the current frustum.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "recon/semantics.h"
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

// The picture at t, as `lfg4d render` and the viewer both build it.
SceneLayers at(const Scene4D& s, const LayerOptions& o, double t) {
  return scene_layers(s, nullptr, o, visible_at(s, t, FramePreference::Observed, frame_period(s)), t, measure_scene(s));
}

TEST(RenderSceneLayers, PointColourings) {
  Scene4D s = small_scene();
  DynamicFrame moving;
  moving.time = 0.5;
  moving.points.push_back({0, 0, 3}, {1, 2, 3}, 1, 0.9f);
  s.dynamic_frames.push_back(moving);
  LayerOptions o;
  EXPECT_EQ(at(s, o, 0.5).points[0].colors[0], (std::array<uint8_t, 3>{10, 20, 30}));
  o.color = PointColoring::Semantic;
  EXPECT_EQ(at(s, o, 0.5).points[0].colors[1], class_color(1));
  o.color = PointColoring::ObservedPredicted;
  o.predicted_cloud = true;
  const SceneLayers op = at(s, o, 0.5);
  ASSERT_EQ(op.points[0].colors.size(), 10u);  // the observed static cloud, then the predicted one
  EXPECT_EQ(op.points[0].colors[0], (Rgb8{kObservedColor[0], kObservedColor[1], kObservedColor[2]}));
  EXPECT_EQ(op.points[0].colors[5], (Rgb8{kPredictedColor[0], kPredictedColor[1], kPredictedColor[2]}));
  o.color = PointColoring::Motion;
  const SceneLayers m = at(s, o, 0.5);
  EXPECT_EQ(m.points[0].colors[0], kStillColor);
  ASSERT_EQ(m.points[1].colors.size(), 1u);  // the moving points at t
  EXPECT_EQ(m.points[1].colors[0], kMovingColor);
  // Depth: distance from the ego camera at t (camera 1 at z = 1) over twice the scene's extent.
  o.color = PointColoring::Depth;
  o.predicted_cloud = false;
  const auto depth = at(s, o, 0.5).points[0].colors;
  const float range = 2 * measure_scene(s).extent;
  for (size_t i = 0; i < depth.size(); ++i)
    EXPECT_EQ(depth[i], turbo((s.static_cloud.position[i] - Eigen::Vector3f(0, 0, 1)).norm() / range)) << i;
  // Filters: class 1 hidden, then a confidence above every static point's.
  o.hidden_classes.set(1);
  EXPECT_EQ(at(s, o, 0.5).points[0].positions.size(), 4u);
  o.confidence_threshold = 0.6f;
  EXPECT_TRUE(at(s, o, 0.5).points[0].positions.empty());
  EXPECT_EQ(parse_point_coloring("observed-predicted"), PointColoring::ObservedPredicted);
  EXPECT_THROW(parse_point_coloring("nope"), Error);
}

TEST(RenderSceneLayers, TrajectoryBoxTrailAndGrid) {
  const Scene4D s = small_scene();
  LayerOptions o;
  o.cameras = o.grid = false;
  const Rgb8 car = class_color(1);
  const Rgba8 car_color = {car[0], car[1], car[2], 255};
  auto box_x_range = [&](const SceneLayers& l) {  // over the box's 24 vertices, drawn before the trail
    float lo = 1e9f, hi = -1e9f;
    for (size_t i = 0, seen = 0; i < l.lines.positions.size() && seen < 24; ++i)
      if (l.lines.colors[i] == car_color) {
        ++seen;
        lo = std::min(lo, l.lines.positions[i].x());
        hi = std::max(hi, l.lines.positions[i].x());
      }
    return std::make_pair(lo, hi);
  };
  const SceneLayers l = at(s, o, 0.5);
  // Observed polyline 0-1 (one blue segment), predicted branch 1-2-3 (two red), the box (12 edges) and
  // the trail to the current pose (one segment, the car's colour: pose 1 is observed).
  EXPECT_EQ(count_color(l.lines, kObservedColor), 2u);
  EXPECT_EQ(count_color(l.lines, kPredictedColor), 4u);
  EXPECT_EQ(count_color(l.lines, car_color), 24u + 2u);
  // The box is placed with the pose at t = 0.5 (x shifted by 1): its corners span x in [0, 2] ...
  EXPECT_EQ(box_x_range(l), std::make_pair(0.0f, 2.0f));
  // ... and between poses at the pose interpolated to t, as the car's splats are.
  EXPECT_EQ(box_x_range(at(s, o, 0.75)), std::make_pair(0.5f, 2.5f));
  // At t = 1 the trail's last segment comes from a predicted pose: red.
  EXPECT_EQ(count_color(at(s, o, 1.0).lines, kPredictedColor), 4u + 2u);
  o.trajectory = o.instances = false;
  o.grid = true;
  const SceneScale scale = measure_scene(s);
  const SceneLayers g = at(s, o, 0.5);
  const int cells = 2 * static_cast<int>(std::ceil(1.2f * scale.extent / scale.grid_step));
  EXPECT_EQ(g.lines.positions.size(), 2u * 2 * (cells + 1));  // cells + 1 lines each way, 2 ends each
  EXPECT_FLOAT_EQ(g.lines.positions[0].y(), scale.ground_y);
}

TEST(RenderSceneLayers, PredictedContentIsTintedAndFramesFilter) {
  const Scene4D s = small_scene();
  LayerOptions o;
  o.predicted_cloud = true;
  o.cameras = o.grid = o.instances = false;
  const SceneLayers l = at(s, o, 0.5);
  ASSERT_EQ(l.points[0].colors.size(), 10u);
  EXPECT_EQ(l.points[0].colors[0], (Rgb8{10, 20, 30})) << "observed points keep their colour";
  const auto tint = [](uint8_t c, uint8_t red) { return static_cast<uint8_t>(std::lround(0.65 * c + 0.35 * red)); };
  EXPECT_EQ(l.points[0].colors[5], (Rgb8{tint(40, kPredictedColor[0]), tint(50, kPredictedColor[1]), tint(60, kPredictedColor[2])}))
      << "predicted points are marked in RGB colouring too";
  o.frames = FrameFilter::Observed;
  const SceneLayers observed = at(s, o, 0.5);
  EXPECT_EQ(observed.points[0].colors.size(), 5u) << "no predicted cloud";
  EXPECT_EQ(count_color(observed.lines, kPredictedColor), 0u);
  EXPECT_EQ(count_color(observed.lines, kObservedColor), 2u);
  o.frames = FrameFilter::Predicted;
  o.predicted_cloud = false;
  const SceneLayers predicted = at(s, o, 0.5);
  EXPECT_EQ(predicted.points[0].colors.size(), 5u) << "only the predicted cloud, shown without asking";
  EXPECT_EQ(predicted.points[0].positions[0].z(), 12.0f);
  EXPECT_EQ(count_color(predicted.lines, kObservedColor), 0u);
  EXPECT_EQ(count_color(predicted.lines, kPredictedColor), 4u);
  EXPECT_EQ(parse_frame_filter("predicted"), FrameFilter::Predicted);
  EXPECT_THROW(parse_frame_filter("future"), Error);
}

// The first picture is the street: sky and far floaters (a model's sky depth) are hidden by default.
TEST(RenderSceneLayers, SkyAndFarFloatersAreHiddenByDefault) {
  Scene4D s = small_scene();
  s.static_cloud.push_back({0, 1.5f, 1000}, {200, 200, 255}, 6, 0.9f);  // background at a sky depth
  s.static_cloud.push_back({1, -3, 8}, {200, 200, 255}, static_cast<uint8_t>(SemanticClass::Sky), 0.9f);
  LayerOptions o;
  EXPECT_EQ(at(s, o, 0.5).points[0].positions.size(), 5u) << "only the five street points";
  const SceneScale scale = measure_scene(s);
  EXPECT_GT((Eigen::Vector3f(0, 1.5f, 1000) - scale.center).norm(), 3 * scale.extent);
  o.max_distance = 0;
  EXPECT_EQ(at(s, o, 0.5).points[0].positions.size(), 6u) << "the floater, with the rule off";
  o.hidden_classes.reset();
  EXPECT_EQ(at(s, o, 0.5).points[0].positions.size(), 7u) << "and the sky point";
}

TEST(RenderSceneLayers, FrustumsNearTheCursorAndTheCurrentPredictionBright) {
  Scene4D s;
  for (int i = 0; i < 20; ++i) {  // 20 observed frames at 10 Hz
    SceneCamera c;
    c.cam_to_world(2, 3) = static_cast<float>(i);
    c.intrinsics = {50, 50, 31.5f, 23.5f};
    c.width = 64;
    c.height = 48;
    c.time = 0.1 * i;
    c.frame_index = i;
    s.cameras.push_back(c);
  }
  LayerOptions o;
  const std::vector<int> near = drawn_cameras(s, o, 1.0);
  ASSERT_EQ(near.size(), 2u * kFrustumTrailFrames + 1);  // frames 5..15
  EXPECT_EQ(near.front(), 5);
  EXPECT_EQ(near.back(), 15);
  o.all_frustums = true;
  EXPECT_EQ(drawn_cameras(s, o, 1.0).size(), 20u);
  o.frames = FrameFilter::Predicted;
  EXPECT_TRUE(drawn_cameras(s, o, 1.0).empty());

  // The small scene's prediction comes from frame 1: bright from t = 0.5 on, faint before.
  const Scene4D small = small_scene();
  LayerOptions lines;
  lines.cameras = lines.grid = lines.instances = false;
  Rgba8 faint = kPredictedColor;
  faint[3] = 70;
  EXPECT_EQ(current_prediction_source(small, visible_at(small, 0.5, FramePreference::Observed, 0), 0.5), 1);
  EXPECT_EQ(current_prediction_source(small, visible_at(small, 0.0, FramePreference::Observed, 0), 0.0), -1);
  EXPECT_EQ(count_color(at(small, lines, 0.5).lines, kPredictedColor), 4u);
  EXPECT_EQ(count_color(at(small, lines, 0.0).lines, faint), 4u);
  EXPECT_EQ(count_color(at(small, lines, 0.0).lines, kPredictedColor), 0u);
}

TEST(RenderSceneLayers, TheCurrentFrustumIsLargerYellowAndHoldsItsImage) {
  Scene4D s = small_scene();
  for (auto& c : s.cameras) c.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  LayerOptions o;
  o.trajectory = o.grid = o.instances = false;
  const SceneLayers l = at(s, o, 0.5);
  EXPECT_EQ(count_color(l.lines, kCurrentColor), 16u);  // 8 edges of camera 1's frustum
  ASSERT_EQ(l.images.size(), 1u);
  EXPECT_EQ(l.images[0].image.data, s.cameras[1].image.data);
  EXPECT_TRUE(at(s, o, -1).images.empty()) << "before the first frame no camera is current";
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
