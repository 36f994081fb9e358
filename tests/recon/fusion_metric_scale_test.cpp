// Metric scale (issue 31 item 1): a scene in the model's units becomes metres from the camera's height
// above the road. Known answers: the fixture street's camera rides 1.5 m above its ground plane; its
// windows, each in a random scale of its own (as a model's are), fused with camera_height 1.5, give the
// true path length in metres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "recon/fusion/fuse.h"
#include "recon/fusion/metric_scale.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

double path_length(const Scene4D& scene) {
  double length = 0;
  const SceneCamera* last = nullptr;
  for (const SceneCamera& c : scene.cameras) {
    if (c.is_future) continue;
    if (last) length += (c.cam_to_world.topRightCorner<3, 1>() - last->cam_to_world.topRightCorner<3, 1>()).norm();
    last = &c;
  }
  return length;
}

Prediction model_like_windows() {
  const test::FixtureScene street;
  Prediction windows = test::cut_into_windows(street.render(), test::WindowCut{});
  windows.kind = Prediction::Kind::Prediction;  // a model's: its units are its own
  return windows;
}

TEST(FusionMetricScale, TheCameraHeightGivesTheTruePathInMetres) {
  const test::FixtureScene street;
  const Prediction truth = street.render();
  double true_path = 0;
  for (int k = 1; k < street.frames; ++k)
    true_path += (street.camera(k / street.hz).topRightCorner<3, 1>() - street.camera((k - 1) / street.hz).topRightCorner<3, 1>()).norm();

  const Prediction windows = model_like_windows();
  FuseReport report;
  const Scene4D in_model_units = fuse_prediction(windows, {}, &report);
  EXPECT_FALSE(in_model_units.metric());
  FuseOptions o;
  o.camera_height = 1.5;  // the fixture's camera: y = -1.5 over the ground plane y = 0
  o.camera_height_from = "--camera-height";
  const Scene4D metric = fuse_prediction(windows, o, &report);
  ASSERT_TRUE(metric.metric());
  EXPECT_NE(metric.scale_from.find("--camera-height"), std::string::npos) << metric.scale_from;
  const double path = path_length(metric);
  std::printf("[ metric scale ] path %.4f m against the truth's %.4f m (model units: %.4f; road height %.4f units)\n", path,
              true_path, path_length(in_model_units), report.road_height);
  EXPECT_NEAR(path / true_path, 1.0, 0.01);
  EXPECT_NEAR(metric.voxel_size / in_model_units.voxel_size, path / path_length(in_model_units), 1e-3);
}

TEST(FusionMetricScale, GroundTruthIsMetresAlreadyAndIsNeverScaled) {
  const test::FixtureScene street;
  FuseOptions o;
  o.camera_height = 3.0;  // wrong on purpose: ground truth keeps its metres
  const Scene4D a = fuse_prediction(street.render(), {}), b = fuse_prediction(street.render(), o);
  EXPECT_TRUE(b.metric());
  EXPECT_EQ(b.scale_from, "ground truth");
  EXPECT_EQ(a.static_cloud.position, b.static_cloud.position);
}

TEST(FusionMetricScale, ScalingAScaleMovesEveryPositionAndKeepsEveryRotation) {
  Scene4D s;
  s.static_cloud.push_back({1, 2, 3}, {0, 0, 0}, 0, 1);
  s.predicted_cloud.push_back({-1, 0, 4}, {0, 0, 0}, 0, 1);
  SceneCamera c;
  c.cam_to_world.topLeftCorner<3, 3>() = Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  c.cam_to_world.topRightCorner<3, 1>() = Eigen::Vector3f(0, -1.5f, 2);
  s.cameras.push_back(c);
  DynamicInstance car;
  car.points.push_back({0.5f, 0, 1}, {0, 0, 0}, 1, 1);
  car.object_to_world.push_back(c.cam_to_world);
  s.instances.push_back(car);
  WindowAlignment w;
  w.window_to_world.topLeftCorner<3, 3>() *= 0.5f;
  w.window_to_world(0, 3) = 1;
  w.scale = 0.5;
  s.windows.push_back(w);
  s.voxel_size = 0.01f;
  scale_scene(s, 2.0);
  EXPECT_EQ(s.static_cloud.position[0], Eigen::Vector3f(2, 4, 6));
  EXPECT_EQ(s.predicted_cloud.position[0], Eigen::Vector3f(-2, 0, 8));
  const Eigen::Matrix3f rotation = c.cam_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3f moved = Eigen::Vector3f(0, -3, 4);
  EXPECT_TRUE((s.cameras[0].cam_to_world.topLeftCorner<3, 3>() - rotation).isZero());
  EXPECT_EQ(Eigen::Vector3f(s.cameras[0].cam_to_world.topRightCorner<3, 1>()), moved);
  EXPECT_EQ(s.instances[0].points.position[0], Eigen::Vector3f(1, 0, 2));
  EXPECT_EQ(Eigen::Vector3f(s.instances[0].object_to_world[0].topRightCorner<3, 1>()), moved);
  EXPECT_FLOAT_EQ(s.windows[0].window_to_world(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(s.windows[0].window_to_world(0, 3), 2.0f);
  EXPECT_FLOAT_EQ(s.windows[0].window_to_world(3, 3), 1.0f);
  EXPECT_DOUBLE_EQ(s.windows[0].scale, 1.0);
  EXPECT_FLOAT_EQ(s.voxel_size, 0.02f);
}

}  // namespace
}  // namespace lfg::fusion
