// Nearest-neighbour sizes on point sets with known spacing, PCA shapes on a plane, and the
// initialisation of static and dynamic splats from a fused scene.
#include <gtest/gtest.h>

#include <random>

#include "splat/init_from_scene.h"
#include "splat/nearest_neighbours.h"
#include "tests/splat/splat_test_scene.h"

namespace lfg::splat {
namespace {

TEST(SplatNearestNeighbours, RegularGridGivesTheSpacing) {
  const float h = 0.25f;
  const PointCloud grid = test::grid_cloud(12, 10, 8, h);
  for (int threads : {1, 2}) {
    const std::vector<float> d = neighbour_rms_distances(grid.position, 3, threads);
    ASSERT_EQ(d.size(), grid.size());
    for (size_t i = 0; i < d.size(); ++i) ASSERT_NEAR(d[i], h, 1e-6f) << "point " << i << " threads " << threads;
  }
}

TEST(SplatNearestNeighbours, KnownNeighbourDistancesAndDegenerateSets) {
  // On a line at 0, 1, 3, 7 the 2 nearest of 0 are at 1 and 3: sqrt((1 + 9) / 2).
  const std::vector<Eigen::Vector3f> line = {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {7, 0, 0}};
  const std::vector<float> d = neighbour_rms_distances(line, 2, 1);
  EXPECT_NEAR(d[0], std::sqrt(5.0f), 1e-6f);
  EXPECT_NEAR(d[3], std::sqrt((16.0f + 36.0f) / 2), 1e-6f);
  EXPECT_EQ(neighbour_rms_distances({{1, 2, 3}}, 3, 1), std::vector<float>{0.0f});  // nobody to measure against
  EXPECT_TRUE(neighbour_rms_distances({}, 3, 1).empty());
  // Duplicates are neighbours at distance 0.
  const std::vector<float> dup = neighbour_rms_distances({{0, 0, 0}, {0, 0, 0}, {2, 0, 0}}, 1, 1);
  EXPECT_EQ(dup[0], 0.0f);
  EXPECT_EQ(dup[1], 0.0f);
  EXPECT_NEAR(dup[2], 2.0f, 1e-6f);
}

TEST(SplatNearestNeighbours, PcaShapeOfAPlaneIsFlatAlongItsNormal) {
  // A grid in the plane through the origin with normal n.
  const Eigen::Vector3f n = Eigen::Vector3f(1, 2, 2).normalized();
  const Eigen::Vector3f u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.push_back(0.1f * (static_cast<float>(i) * u + static_cast<float>(j) * v));
  const std::vector<LocalShape> shapes = neighbour_shapes(plane, 10, 1);
  for (size_t i = 0; i < shapes.size(); ++i) {
    const Eigen::Matrix3f axes = shapes[i].rotation.toRotationMatrix();
    ASSERT_NEAR(std::abs(axes.col(2).dot(n)), 1.0f, 1e-4f) << "point " << i;
    ASSERT_NEAR(shapes[i].relative_sigma.z(), 0.0f, 1e-3f);
    ASSERT_NEAR(shapes[i].relative_sigma.squaredNorm(), 3.0f, 1e-4f);  // RMS 1
    ASSERT_GE(shapes[i].relative_sigma.x(), shapes[i].relative_sigma.y());
  }
}

TEST(SplatInit, StaticSplatsFromVoxelPoints) {
  Scene4D scene = test::small_scene();
  scene.static_cloud.confidence[0] = 0.0f;  // below the opacity floor
  scene.static_cloud.confidence[1] = 1.0f;  // above the ceiling
  const GaussianScene splats = init_from_scene(scene);
  ASSERT_EQ(splats.static_gaussians.size(), scene.static_cloud.size());
  for (size_t i = 0; i < splats.static_gaussians.size(); ++i) {
    const Gaussian& g = splats.static_gaussians[i];
    ASSERT_EQ(g.position, scene.static_cloud.position[i]);
    ASSERT_NEAR(g.scale.x(), 0.1f, 1e-6f);  // the grid spacing
    ASSERT_EQ(g.scale.x(), g.scale.y());
    ASSERT_EQ(g.scale.x(), g.scale.z());
    ASSERT_EQ(g.label, scene.static_cloud.label[i]);
    for (int c = 0; c < 3; ++c) ASSERT_FLOAT_EQ(g.color[c], scene.static_cloud.color[i][c] / 255.0f);
  }
  EXPECT_FLOAT_EQ(splats.static_gaussians[0].opacity, 0.05f);
  EXPECT_FLOAT_EQ(splats.static_gaussians[1].opacity, 0.99f);
  EXPECT_FLOAT_EQ(splats.static_gaussians[2].opacity, scene.static_cloud.confidence[2]);
}

TEST(SplatInit, ScalesAreClampedToTheVoxelSize) {
  PointCloud sparse;
  sparse.push_back({0, 0, 0}, {1, 2, 3}, 0, 1);
  sparse.push_back({10, 0, 0}, {1, 2, 3}, 0, 1);  // 10 apart: far beyond 3 voxels
  sparse.push_back({0, 0, 0.001f}, {1, 2, 3}, 0, 1);
  InitOptions options;
  options.neighbours = 1;
  const std::vector<Gaussian> g = gaussians_from_points(sparse, 0.1f, options);
  EXPECT_FLOAT_EQ(g[1].scale.x(), 0.3f);   // 3 x voxel
  EXPECT_FLOAT_EQ(g[0].scale.x(), 0.01f);  // 0.1 x voxel
  PointCloud lone;
  lone.push_back({0, 0, 0}, {1, 2, 3}, 0, 1);
  EXPECT_FLOAT_EQ(gaussians_from_points(lone, 0.1f).front().scale.x(), 0.1f);  // one voxel
}

TEST(SplatInit, PcaOrientedSplatsLieFlatOnAPlane) {
  PointCloud floor = test::grid_cloud(15, 1, 15, 0.1f);  // the y = 0 plane
  InitOptions options;
  options.shape = SplatShape::PcaOriented;
  const std::vector<Gaussian> g = gaussians_from_points(floor, 0.1f, options);
  const std::vector<Gaussian> spheres = gaussians_from_points(floor, 0.1f);
  for (size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3f thin_axis = g[i].rotation.toRotationMatrix().col(2);
    ASSERT_NEAR(std::abs(thin_axis.y()), 1.0f, 1e-4f);
    ASSERT_NEAR(g[i].scale.z(), options.min_axis_ratio * spheres[i].scale.x(), 1e-6f);  // thin, but not zero
    ASSERT_GT(g[i].scale.y(), g[i].scale.z() * 5);
  }
}

TEST(SplatInit, DynamicSplatsStayInTheObjectFrameWithItsPoses) {
  const Scene4D scene = test::small_scene();
  const GaussianScene splats = init_from_scene(scene);
  ASSERT_EQ(splats.objects.size(), 1u);
  const DynamicObject& car = splats.objects[0];
  EXPECT_EQ(car.instance, 7);
  EXPECT_EQ(car.label, 1);
  EXPECT_EQ(car.times, scene.instances[0].times);
  EXPECT_EQ(car.is_future, scene.instances[0].is_future);
  ASSERT_EQ(car.gaussians.size(), scene.instances[0].points.size());
  EXPECT_EQ(car.gaussians[5].position, scene.instances[0].points.position[5]);
  // Placed at t = 0.15 (between frames 1 and 2) the object is at x offset 1.75.
  const std::vector<Gaussian> moving = splats.dynamic_at_time(0.15);
  ASSERT_EQ(moving.size(), car.gaussians.size());
  EXPECT_TRUE(moving[5].position.isApprox(car.gaussians[5].position + Eigen::Vector3f(1.75f, 0, 3), 1e-5f));
}

}  // namespace
}  // namespace lfg::splat
