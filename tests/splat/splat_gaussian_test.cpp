// DynamicObject::pose_at and GaussianScene::at_time against hand-computed poses.
#include <gtest/gtest.h>

#include <cmath>

#include "splat/gaussian.h"

namespace lfg::splat {
namespace {

Eigen::Matrix4f pose(float yaw_about_z, const Eigen::Vector3f& t) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisf(yaw_about_z, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  m.topRightCorner<3, 1>() = t;
  return m;
}

DynamicObject turning_object() {
  DynamicObject object;
  object.times = {1.0, 2.0, 4.0};
  object.object_to_world = {pose(0, {0, 0, 0}), pose(static_cast<float>(M_PI / 2), {2, 0, 0}),
                            pose(static_cast<float>(M_PI / 2), {2, 4, 0})};
  object.is_future = {false, false, true};
  Gaussian g;
  g.position = {1, 0, 0};
  object.gaussians = {g};
  return object;
}

TEST(SplatGaussian, PoseAtSlerpsRotationAndLerpsTranslation) {
  const DynamicObject object = turning_object();
  const Eigen::Matrix4f mid = object.pose_at(1.5);
  EXPECT_TRUE(mid.isApprox(pose(static_cast<float>(M_PI / 4), {1, 0, 0}), 1e-5f)) << mid;
  const Eigen::Matrix4f quarter = object.pose_at(2.5);  // a quarter of the way from key 2 to key 3
  EXPECT_TRUE(quarter.isApprox(pose(static_cast<float>(M_PI / 2), {2, 1, 0}), 1e-5f)) << quarter;
  EXPECT_TRUE(object.pose_at(2.0).isApprox(object.object_to_world[1], 1e-6f));
}

TEST(SplatGaussian, PoseAtHoldsEndsAndVisibilityIsTheKeyRange) {
  const DynamicObject object = turning_object();
  EXPECT_TRUE(object.pose_at(0.0).isApprox(object.object_to_world.front()));
  EXPECT_TRUE(object.pose_at(9.0).isApprox(object.object_to_world.back()));
  EXPECT_FALSE(object.visible_at(0.99));
  EXPECT_TRUE(object.visible_at(1.0));
  EXPECT_TRUE(object.visible_at(4.0));
  EXPECT_FALSE(object.visible_at(4.01));
}

TEST(SplatGaussian, AtTimePlacesObjectsAndKeepsStaticSplats) {
  GaussianScene scene;
  scene.static_gaussians.resize(3);
  scene.objects = {turning_object()};
  EXPECT_EQ(scene.dynamic_count(), 1u);
  EXPECT_EQ(scene.at_time(0.5).size(), 3u);  // object not yet visible
  const std::vector<Gaussian> at2 = scene.at_time(2.0);
  ASSERT_EQ(at2.size(), 4u);
  // (1,0,0) turned 90 degrees about z is (0,1,0), then moved by (2,0,0).
  EXPECT_TRUE(at2.back().position.isApprox(Eigen::Vector3f(2, 1, 0), 1e-5f)) << at2.back().position.transpose();
  EXPECT_NEAR(std::abs(at2.back().rotation.dot(Eigen::Quaternionf(Eigen::AngleAxisf(M_PI / 2, Eigen::Vector3f::UnitZ())))),
              1.0, 1e-5);
  const std::vector<Gaussian> moving = scene.dynamic_at_time(2.0);
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_TRUE(moving[0].position.isApprox(at2.back().position));
}

}  // namespace
}  // namespace lfg::splat
