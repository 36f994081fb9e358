// Depth sorting of splats: far-to-near order, stability of equal keys, the worker's behaviour.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <random>

#include "render/camera.h"
#include "render/splat_sort.h"

namespace lfg::render {
namespace {

TEST(RenderSplatSort, OrdersFarToNear) {
  const std::vector<Eigen::Vector3f> p = {{0, 0, 5}, {0, 0, 1}, {0, 0, 9}, {1, 2, 3}};
  std::vector<uint32_t> order;
  SortScratch scratch;
  sort_far_to_near(p, depth_row(Eigen::Matrix4f::Identity()), order, scratch);
  EXPECT_EQ(order, (std::vector<uint32_t>{2, 0, 3, 1}));
  // Seen from the other side (a camera at z = 10 looking along -z) the order reverses.
  const Eigen::Matrix4f back = look_at({0, 0, 10}, {0, 0, 0});
  Camera cam;
  cam.cam_to_world = back;
  sort_far_to_near(p, depth_row(cam.world_to_camera()), order, scratch);
  EXPECT_EQ(order, (std::vector<uint32_t>{1, 3, 0, 2}));
}

TEST(RenderSplatSort, EqualDepthsKeepInputOrder) {
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < 6; ++i) p.push_back({static_cast<float>(i), 0, i % 2 ? 2.0f : 4.0f});
  std::vector<uint32_t> order;
  SortScratch scratch;
  sort_far_to_near(p, depth_row(Eigen::Matrix4f::Identity()), order, scratch);
  EXPECT_EQ(order, (std::vector<uint32_t>{0, 2, 4, 1, 3, 5}));
  std::vector<Eigen::Vector3f> same(5, Eigen::Vector3f(0, 0, 1));
  sort_far_to_near(same, depth_row(Eigen::Matrix4f::Identity()), order, scratch);
  EXPECT_EQ(order, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
}

TEST(RenderSplatSort, MatchesAStableSortOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-50, 50);
  std::vector<Eigen::Vector3f> p(20000);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  const Eigen::Vector4f row = depth_row(look_at({3, -4, -80}, {0, 0, 0}).inverse());
  std::vector<uint32_t> order;
  SortScratch scratch;
  sort_far_to_near(p, row, order, scratch);
  auto depth = [&](uint32_t i) { return row.head<3>().dot(p[i]) + row.w(); };
  // 16-bit bins over a ~170 m range: neighbours may only be out of order within one bin (~2.6 mm).
  const float bin = 180.0f / 65535;
  for (size_t i = 1; i < order.size(); ++i) EXPECT_GE(depth(order[i - 1]) + bin, depth(order[i]));
  std::vector<uint32_t> sorted_copy = order;
  std::sort(sorted_copy.begin(), sorted_copy.end());
  for (uint32_t i = 0; i < sorted_copy.size(); ++i) ASSERT_EQ(sorted_copy[i], i);  // a permutation
}

TEST(RenderSplatSort, StaticAndDynamicPositionsSortAsOneArray) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10, 10);
  std::vector<Eigen::Vector3f> fixed(3000), moving(700);
  for (auto& x : fixed) x = {u(rng), u(rng), u(rng)};
  for (auto& x : moving) x = {u(rng), u(rng), 3 * u(rng)};  // a wider depth range than the static ones
  std::vector<Eigen::Vector3f> all = fixed;
  all.insert(all.end(), moving.begin(), moving.end());
  const Eigen::Vector4f row = depth_row(look_at({1, 2, -30}, {0, 0, 0}).inverse());
  std::vector<uint32_t> split, joined;
  SortScratch scratch;
  sort_far_to_near(fixed, moving, row, split, scratch);
  sort_far_to_near(all, row, joined, scratch);
  EXPECT_EQ(split, joined);
}

TEST(RenderSplatSort, WorkerSortsDynamicPositionsWithTheStaticOnes) {
  SplatSorter sorter;
  sorter.set_positions({{0, 0, 2}, {0, 0, 4}});
  sorter.request(Eigen::Matrix4f::Identity());
  EXPECT_EQ(sorter.wait()->order, (std::vector<uint32_t>{1, 0}));
  // A moving position between the static ones, then one nearer than both: same view, new orders.
  sorter.set_dynamic_positions({{0, 0, 3}});
  EXPECT_EQ(sorter.wait()->order, (std::vector<uint32_t>{1, 2, 0}));
  sorter.set_dynamic_positions({{0, 0, 1}, {0, 0, 5}});
  EXPECT_EQ(sorter.wait()->order, (std::vector<uint32_t>{3, 1, 0, 2}));
  // New static positions drop the moving ones.
  sorter.set_positions({{0, 0, 1}, {0, 0, 0.5f}});
  EXPECT_EQ(sorter.wait()->order, (std::vector<uint32_t>{0, 1}));
}

TEST(RenderSplatSort, WorkerSortsOnRequestAndSkipsUnchangedDirections) {
  SplatSorter sorter;
  EXPECT_EQ(sorter.latest(), nullptr);
  sorter.set_positions({{0, 0, 1}, {0, 0, 3}, {0, 0, 2}});
  sorter.request(Eigen::Matrix4f::Identity());
  const auto first = sorter.wait();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->order, (std::vector<uint32_t>{1, 2, 0}));
  Eigen::Matrix4f moved = Eigen::Matrix4f::Identity();
  moved(2, 3) = -0.5f;  // moving along the view axis changes no order: no new sort
  sorter.request(moved);
  EXPECT_EQ(sorter.wait()->generation, first->generation);
  Camera back;
  back.cam_to_world = look_at({0, 0, 10}, {0, 0, 0});
  sorter.request(back.world_to_camera());
  const auto second = sorter.wait();
  EXPECT_GT(second->generation, first->generation);
  EXPECT_EQ(second->order, (std::vector<uint32_t>{0, 2, 1}));
}

}  // namespace
}  // namespace lfg::render
