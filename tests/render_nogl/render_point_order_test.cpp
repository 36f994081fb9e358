// The Z-order the point pass draws in: a permutation that keeps neighbours in space together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "render/point_order.h"

namespace lfg::render {
namespace {

bool is_permutation(std::vector<uint32_t> order, size_t n) {
  std::sort(order.begin(), order.end());
  for (uint32_t i = 0; i < order.size(); ++i)
    if (order[i] != i) return false;
  return order.size() == n;
}

TEST(RenderPointOrder, CubeCornersComeInZOrder) {
  // Corner k has x from bit 0, y from bit 1, z from bit 2 of k; listed backwards.
  std::vector<Eigen::Vector3f> corners;
  for (int k = 7; k >= 0; --k) corners.push_back(Eigen::Vector3f(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  EXPECT_EQ(locality_order(corners), (std::vector<uint32_t>{7, 6, 5, 4, 3, 2, 1, 0}));
}

TEST(RenderPointOrder, ConsecutivePointsAreNeighbours) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-40, 40);
  std::vector<Eigen::Vector3f> p(50000);
  for (auto& x : p) x = {u(rng), 0.1f * u(rng), u(rng)};
  const std::vector<uint32_t> order = locality_order(p);
  ASSERT_TRUE(is_permutation(order, p.size()));
  double random_steps = 0, ordered_steps = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    random_steps += (p[i] - p[i - 1]).norm();
    ordered_steps += (p[order[i]] - p[order[i - 1]]).norm();
  }
  // In input order a step averages about 40 m; in Z-order about 2 m (mostly the spacing of the points,
  // with a few jumps between cells).
  EXPECT_LT(ordered_steps, random_steps / 10);
}

TEST(RenderPointOrder, NonFinitePositionsAndEdgeCases) {
  EXPECT_TRUE(locality_order({}).empty());
  EXPECT_EQ(locality_order({{1, 2, 3}}), (std::vector<uint32_t>{0}));
  const float nan = std::nanf("");
  const std::vector<Eigen::Vector3f> p = {{1, 1, 1}, {nan, 0, 0}, {0, 0, 0}, {2, 2, 2}};
  const std::vector<uint32_t> order = locality_order(p);
  EXPECT_TRUE(is_permutation(order, p.size()));
  EXPECT_EQ(order.back(), 3u);  // the far corner of the box last
}

}  // namespace
}  // namespace lfg::render

namespace lfg::render {
namespace {

TEST(RenderPointOrder, LayerIsReorderedOnceWithItsColours) {
  PointLayer layer;
  for (int k = 7; k >= 0; --k) layer.positions.push_back(Eigen::Vector3f(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  layer.colors = {{7, 7, 7}, {6, 6, 6}};  // the rest missing: white
  order_for_locality(layer);
  EXPECT_TRUE(layer.in_locality_order);
  ASSERT_EQ(layer.positions.size(), 8u);
  ASSERT_EQ(layer.colors.size(), 8u);
  EXPECT_EQ(layer.positions.front(), Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(layer.positions.back(), Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(layer.colors.back(), (std::array<uint8_t, 3>{7, 7, 7}));
  EXPECT_EQ(layer.colors[6], (std::array<uint8_t, 3>{6, 6, 6}));
  EXPECT_EQ(layer.colors.front(), (std::array<uint8_t, 3>{255, 255, 255}));
  // A layer marked as ordered is left alone.
  std::swap(layer.positions.front(), layer.positions.back());
  const PointLayer before = layer;
  order_for_locality(layer);
  EXPECT_EQ(layer.positions, before.positions);
}

}  // namespace
}  // namespace lfg::render
