// The 3D view's camera: the orbit view fitted to the scene for the viewport's aspect ratio (wide and
// tall), and the camera modes (through a frame, follow the ego car, fly) with their glides.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tests/ui/ui_synthetic_scene.h"
#include "ui/camera_controller.h"

namespace lfg::ui {
namespace {

// How far the box's corners reach towards the image edges (1 = on the edge) in CAM, or a negative
// value when a corner is behind the camera.
float corner_fill(const render::Camera& cam, const render::SceneScale& s) {
  float fill = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p(corner & 1 ? s.hi.x() : s.lo.x(), corner & 2 ? s.hi.y() : s.lo.y(),
                            corner & 4 ? s.hi.z() : s.lo.z());
    const auto px = cam.project(p);
    if (!px) return -1;
    fill = std::max({fill, std::abs(px->x() - cam.intrinsics.cx) / (cam.width / 2.0f),
                     std::abs(px->y() - cam.intrinsics.cy) / (cam.height / 2.0f)});
  }
  return fill;
}

render::Camera framed(const Scene4D& scene, const render::SceneScale& scale, int width, int height) {
  CameraController c;
  c.frame_scene(scene, scale, static_cast<float>(width) / height);
  return c.camera(CameraMode::Orbit, scene, -1, width, height, 0);
}

TEST(UiCameraController, OrbitFitsTheSceneInAWideAndATallViewport) {
  const Scene4D scene = test::make_two_window_scene();  // 14 m of drive along x, a 4 m wall at z = 5
  const render::SceneScale scale = render::measure_scene(scene);
  ASSERT_GT(scale.hi.x() - scale.lo.x(), 10);
  const render::Camera wide = framed(scene, scale, 1600, 400), tall = framed(scene, scale, 400, 1600);
  // Every corner of the scene's box is in view, and the box fills the view (the margin is 0.92).
  for (const render::Camera* cam : {&wide, &tall}) {
    const float fill = corner_fill(*cam, scale);
    EXPECT_LE(fill, 0.921f) << cam->width << "x" << cam->height;
    EXPECT_GT(fill, 0.85f) << cam->width << "x" << cam->height;
  }
  // A tall viewport is narrow: the long drive needs the camera further away.
  const float d_wide = (wide.position() - scale.center).norm(), d_tall = (tall.position() - scale.center).norm();
  EXPECT_GT(d_tall, 2.5f * d_wide);
  // Same direction whatever the aspect: only the distance changes.
  EXPECT_GT(wide.forward().dot(tall.forward()), 0.9999f);
}

TEST(UiCameraController, FitDistanceGrowsWithTheBoxAndShrinksWithAWiderView) {
  render::OrbitView view;  // looks along +z from the target, 20 degrees down
  const Eigen::Vector3f lo(-1, -1, -1), hi(1, 1, 1);
  const float square = fit_orbit_distance(view, lo, hi, 1.0f);
  EXPECT_NEAR(fit_orbit_distance(view, 2 * lo, 2 * hi, 1.0f), 2 * square, 1e-4f * square);
  EXPECT_LT(fit_orbit_distance(view, lo, hi, 3.0f), square);
  // Cubes are as high as they are wide: a wider view than 1:1 is limited by the height.
  EXPECT_NEAR(fit_orbit_distance(view, lo, hi, 3.0f), fit_orbit_distance(view, lo, hi, 6.0f), 1e-4f * square);
}

TEST(UiCameraController, ThroughFrameGlidesToTheFramesCamera) {
  const Scene4D scene = test::make_two_window_scene();
  CameraController c;
  c.frame_scene(scene, render::measure_scene(scene), 2.0f);
  const render::Camera orbit = c.camera(CameraMode::Orbit, scene, -1, 320, 160, 0);
  const render::Camera start = c.camera(CameraMode::ThroughFrame, scene, 3, 320, 160, 0);
  EXPECT_TRUE(c.gliding());
  EXPECT_TRUE(start.position().isApprox(orbit.position(), 1e-4f));  // a glide starts where the view was
  const render::Camera half = c.camera(CameraMode::ThroughFrame, scene, 3, 320, 160, 0.2);
  const Eigen::Vector3f frame_position = scene.cameras[3].cam_to_world.topRightCorner<3, 1>();
  EXPECT_GT((half.position() - frame_position).norm(), 0.05f);
  EXPECT_LT((half.position() - frame_position).norm(), (orbit.position() - frame_position).norm());
  const render::Camera end = c.camera(CameraMode::ThroughFrame, scene, 3, 320, 160, 1.0);
  EXPECT_FALSE(c.gliding());
  EXPECT_TRUE(end.cam_to_world.isApprox(scene.cameras[3].cam_to_world, 1e-5f));
  // The frame's intrinsics, its 160x96 image letterboxed in the 320x160 view: scaled to its height
  // (x 160/96), with bars left and right.
  EXPECT_NEAR(end.intrinsics.fx, 100 * 160.0f / 96, 1e-3f);
}

TEST(UiCameraController, FollowEgoStaysBehindAndAboveTheCarAtTheCursor) {
  const Scene4D scene = test::make_two_window_scene();
  CameraController c;
  c.frame_scene(scene, render::measure_scene(scene), 2.0f);
  c.camera(CameraMode::FollowEgo, scene, 5, 320, 160, 0);
  const render::Camera cam = c.camera(CameraMode::FollowEgo, scene, 5, 320, 160, 1.0);
  const Eigen::Matrix4f& ego = scene.cameras[5].cam_to_world;
  const Eigen::Vector3f offset = cam.position() - ego.topRightCorner<3, 1>();
  EXPECT_LT(offset.dot(ego.block<3, 1>(0, 2)), 0);  // behind
  EXPECT_LT(offset.dot(ego.block<3, 1>(0, 1)), 0);  // above (y points down)
  EXPECT_GT(cam.forward().dot(ego.block<3, 1>(0, 2)), 0.8f);  // looking the way the car drives
  // With no frame at the cursor, follow falls back to the orbit view.
  const render::Camera none = c.camera(CameraMode::FollowEgo, scene, -1, 320, 160, 1.0);
  EXPECT_TRUE(none.cam_to_world.isApprox(render::orbit_camera(c.orbit_view(), 320, 160).cam_to_world, 1e-4f));
}

TEST(UiCameraController, FlyStartsFromTheLastViewAndMovesAlongItsAxes) {
  const Scene4D scene = test::make_two_window_scene();
  CameraController c;
  c.frame_scene(scene, render::measure_scene(scene), 2.0f);
  const render::Camera orbit = c.camera(CameraMode::Orbit, scene, -1, 320, 160, 0);
  const render::Camera fly = c.camera(CameraMode::Fly, scene, -1, 320, 160, 1.0);
  EXPECT_TRUE(fly.cam_to_world.isApprox(orbit.cam_to_world, 1e-4f));
  c.fly_move(Eigen::Vector3f(0, 0, 2));
  const render::Camera moved = c.camera(CameraMode::Fly, scene, -1, 320, 160, 0);
  const Eigen::Vector3f step = moved.position() - fly.position();
  EXPECT_TRUE(step.isApprox(2 * fly.forward(), 1e-4f));
}

TEST(UiCameraController, BlendedPosesAreRigidAndHitTheEnds) {
  Eigen::Matrix4f a = Eigen::Matrix4f::Identity(), b = Eigen::Matrix4f::Identity();
  b.topLeftCorner<3, 3>() = Eigen::AngleAxisf(1.2f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  b.topRightCorner<3, 1>() = Eigen::Vector3f(4, 0, 2);
  EXPECT_TRUE(blend_poses(a, b, 0).isApprox(a, 1e-6f));
  EXPECT_TRUE(blend_poses(a, b, 1).isApprox(b, 1e-5f));
  const Eigen::Matrix4f mid = blend_poses(a, b, 0.5f);
  const Eigen::Matrix3f r = mid.topLeftCorner<3, 3>();
  EXPECT_TRUE((r * r.transpose()).isApprox(Eigen::Matrix3f::Identity(), 1e-5f));
  EXPECT_NEAR(Eigen::AngleAxisf(r).angle(), 0.6f, 1e-4f);
  const Eigen::Vector3f position = mid.topRightCorner<3, 1>();
  EXPECT_TRUE(position.isApprox(Eigen::Vector3f(2, 0, 1), 1e-6f));
}

}  // namespace
}  // namespace lfg::ui
