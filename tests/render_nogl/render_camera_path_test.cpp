// Camera paths for `lfg4d render --video` and the distance-chosen splats it draws: known poses at
// known times, and each cell's level from its distance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "recon/error.h"
#include "render/camera_path.h"
#include "render/view_lod.h"
#include "tests/common/test_support.h"

namespace lfg::render {
namespace {

Scene4D two_cameras() {
  Scene4D s;
  for (int k = 0; k < 2; ++k) {
    SceneCamera c;
    c.frame_index = k;
    c.time = 1.0 + 2.0 * k;
    c.cam_to_world.topLeftCorner<3, 3>() = Eigen::AngleAxisf(k * 0.5f, Eigen::Vector3f::UnitY()).toRotationMatrix();
    c.cam_to_world(2, 3) = 10.0f * k;
    s.cameras.push_back(c);
  }
  SceneCamera future = s.cameras[1];  // predicted frames do not steer the path
  future.is_future = true;
  future.time = 2;
  future.cam_to_world(0, 3) = 100;
  s.cameras.push_back(future);
  for (int i = 0; i < 100; ++i) s.static_cloud.push_back({0.1f * i, 1, 0.1f * i}, {1, 2, 3}, 0, 1);
  return s;
}

TEST(RenderCameraPath, EgoIsInterpolatedBetweenObservedFramesAndHeldOutside) {
  const Scene4D scene = two_cameras();
  EXPECT_EQ(timeline_span(scene), std::make_pair(1.0, 3.0));
  const Eigen::Matrix4f mid = ego_pose_at(scene, 2.0);
  const Eigen::Vector3f centre = mid.topRightCorner<3, 1>();
  EXPECT_TRUE(centre.isApprox(Eigen::Vector3f(0, 0, 5)));
  const Eigen::AngleAxisf turn(Eigen::Matrix3f(mid.topLeftCorner<3, 3>()));
  EXPECT_NEAR(turn.angle(), 0.25f, 1e-5f);
  EXPECT_TRUE(ego_pose_at(scene, 0.0).isApprox(scene.cameras[0].cam_to_world));
  EXPECT_TRUE(ego_pose_at(scene, 9.0).isApprox(scene.cameras[1].cam_to_world));
}

TEST(RenderCameraPath, FollowIsTheChaseCameraOfTheEgoAtT) {
  const Scene4D scene = two_cameras();
  const CameraPath path = parse_camera_path("follow:2,1,3", scene);
  const Camera camera = path_camera(path, scene, 2.0, 0.5, 64, 48);
  EXPECT_TRUE(camera.cam_to_world.isApprox(follow_ego(ego_pose_at(scene, 2.0), 2, 1, 3)));
  EXPECT_EQ(camera.width, 64);
  EXPECT_NEAR(camera.intrinsics.fy, 24 / std::tan(30 * M_PI / 180), 1e-3);  // 60 degrees vertical
}

TEST(RenderCameraPath, OrbitTurnsOverTheVideo) {
  const Scene4D scene = two_cameras();
  const CameraPath path = parse_camera_path("orbit:10,5,2", scene);
  EXPECT_EQ(path.turns, 2);
  const Eigen::Vector3f target = ego_pose_at(scene, 1.0).topRightCorner<3, 1>();
  const Camera start = path_camera(path, scene, 1.0, 0.0, 64, 48), half = path_camera(path, scene, 1.0, 0.25, 64, 48);
  EXPECT_NEAR((start.position() - target).norm(), 5, 1e-4);
  // A quarter of the video is half a turn of two: the eye is opposite.
  const Eigen::Vector3f a = start.position() - target, b = half.position() - target;
  EXPECT_NEAR(a.x(), -b.x(), 1e-4);
  EXPECT_NEAR(a.z(), -b.z(), 1e-4);
}

TEST(RenderCameraPath, KeyframesBlendAndHold) {
  const Scene4D scene = two_cameras();
  const auto file = test::scratch_dir("camera_path") / "path.json";
  std::ofstream(file) << R"({"fov_y_deg": 40, "keyframes": [
      {"time": 4, "cam_to_world": [[1,0,0,4],[0,1,0,0],[0,0,1,0],[0,0,0,1]]},
      {"time": 0, "eye": [0, 0, 0], "target": [0, 0, 1]}]})";
  const CameraPath path = parse_camera_path(file.string(), scene);
  ASSERT_EQ(path.keyframes.size(), 2u);
  EXPECT_EQ(path.keyframes[0].time, 0);  // sorted by time
  EXPECT_TRUE(path_camera(path, scene, 1.0, 0, 64, 48).position().isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(path_camera(path, scene, 8.0, 0, 64, 48).position().isApprox(Eigen::Vector3f(4, 0, 0)));
  EXPECT_TRUE(path_camera(path, scene, -1.0, 0, 64, 48).position().isApprox(Eigen::Vector3f(0, 0, 0)));
}

TEST(RenderCameraPath, BadSpecsAreNamed) {
  const Scene4D scene = two_cameras();
  EXPECT_THROW(parse_camera_path("follow:1,2,3,4", scene), Error);
  EXPECT_THROW(parse_camera_path("follow:a", scene), Error);
  EXPECT_THROW(parse_camera_path("orbit:10,0", scene), Error);
  EXPECT_THROW(parse_camera_path("followme", scene), Error);
  const auto dir = test::scratch_dir("camera_path_bad");
  std::ofstream(dir / "empty.json") << R"({"keyframes": []})";
  test::expect_file_error([&] { parse_camera_path((dir / "empty.json").string(), scene); }, (dir / "empty.json").string());
  test::expect_file_error([&] { parse_camera_path((dir / "none.json").string(), scene); }, (dir / "none.json").string());
}

TEST(RenderViewLod, NearCellsKeepEverySplatFarOnesTakeMergedLevels) {
  // Level 0: 1000 splats on a line; level 1: 100 merged ones, voxel 1.
  splat::LodLevel fine, coarse;
  for (int i = 0; i < 1000; ++i) {
    splat::Gaussian g;
    g.position = {0, 0, 0.1f * i};
    fine.splats.push_back(g);
    if (i % 10 == 0) coarse.splats.push_back(g);
  }
  coarse.voxel = 1;
  const ViewLod lod({fine, coarse});
  Camera camera;  // at the origin looking along +z
  camera.intrinsics = {100, 100, 50, 50};
  camera.width = camera.height = 100;
  // A voxel of 1 spans 100 / d pixels, at most 10 from d = 10 on. Cells are 4 units: those starting
  // at 0, 4 and 8 are nearer than 10 and keep every splat (z < 12: 120); beyond, one a unit (88).
  const std::vector<splat::Gaussian> chosen = lod.select(camera, 10);
  size_t near = 0;
  for (const splat::Gaussian& g : chosen) near += g.position.z() < 12;
  EXPECT_EQ(near, 120u);
  EXPECT_EQ(chosen.size(), 120u + 88u);
  camera.cam_to_world(2, 2) = -1;             // looking back along -z (x flipped to stay a rotation)
  camera.cam_to_world(0, 0) = -1;
  camera.cam_to_world(2, 3) = -20;
  EXPECT_TRUE(lod.select(camera, 10).empty());  // everything behind
}

}  // namespace
}  // namespace lfg::render
