// The road-geometry loss on a level camera 1.5 units above a flat road (camera y down): the road's
// depth where each ray meets the plane, a car's where its column touches the road, and nothing
// where the road is not in sight.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "recon/semantics.h"
#include "recon/train/road_geometry_loss.h"

namespace lfg::train {
namespace {

constexpr int kH = 48, kW = 64;
constexpr double kFocal = 60, kHeight = 1.5, kFar = 80;
constexpr int64_t kRoadClass = static_cast<int64_t>(SemanticClass::Road);
constexpr int64_t kVehicleClass = static_cast<int64_t>(SemanticClass::Vehicle);
constexpr int64_t kBackground = static_cast<int64_t>(SemanticClass::Background);

// Depth of the road at row v (rows below the horizon at the image's centre row).
double road_depth(int v) { return kHeight * kFocal / (v - (kH - 1) * 0.5); }

struct Frame {
  torch::Tensor points = torch::empty({kH, kW, 3});
  torch::Tensor classes = torch::full({kH, kW}, kBackground, torch::kLong);
  void put(int v, int u, double z, int64_t c) {
    points[v][u][0] = (u - (kW - 1) * 0.5) * z / kFocal;
    points[v][u][1] = (v - (kH - 1) * 0.5) * z / kFocal;
    points[v][u][2] = z;
    classes[v][u] = c;
  }
};

// Road below the horizon (rows 26 and down: nearer than 69 units), a wall at kFar above it.
Frame flat_road() {
  Frame f;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      if (v >= 26) f.put(v, u, road_depth(v), kRoadClass);
      else f.put(v, u, kFar, kBackground);
    }
  return f;
}

TEST(RoadGeometryLoss, AFlatRoadIsItsOwnTarget) {
  const Frame f = flat_road();
  const torch::Tensor target = road_geometry_targets(f.points, f.classes);
  for (int v : {26, 30, 40, 47})
    EXPECT_NEAR(target[v][10].item<double>() / road_depth(v), 1.0, 1e-4) << "row " << v;
  EXPECT_EQ(target[10][10].item<double>(), 0.0);  // not road: no target
  torch::Tensor has;
  EXPECT_LT(road_geometry_loss(f.points.view({1, 1, kH, kW, 3}), f.classes.view({1, 1, kH, kW}), RoadWeighting::kPerPixel, &has).item<double>(), 1e-4);
  EXPECT_EQ(has.item<double>(), 1.0);
}

TEST(RoadGeometryLoss, AFarRoadSqueezedNearIsPulledBackToThePlane) {
  // The student's fault on real frames: the road's depth right near the camera, too near far off.
  // Depth z' = z for z <= 8, 8 (z / 8)^0.5 beyond; the nearer half of the road (rows 37-47) is right.
  Frame f = flat_road();
  for (int v = 26; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const double z = road_depth(v);
      f.put(v, u, z <= 8 ? z : 8 * std::sqrt(z / 8), kRoadClass);
    }
  const torch::Tensor target = road_geometry_targets(f.points, f.classes);
  EXPECT_NEAR(target[47][5].item<double>() / road_depth(47), 1.0, 1e-3);
  EXPECT_NEAR(target[28][5].item<double>() / road_depth(28), 1.0, 1e-3);  // 20 units, predicted at 12.6
  torch::Tensor has;
  EXPECT_GT(road_geometry_loss(f.points.view({1, 1, kH, kW, 3}), f.classes.view({1, 1, kH, kW}), RoadWeighting::kPerPixel, &has).item<double>(), 0.1);
}

TEST(RoadGeometryLoss, ACarHasTheDepthOfItsRoadContactAndOnlyWhereItTouchesTheRoad) {
  Frame f = flat_road();
  // A car's back at depth 10 in columns 20-29: it stands on the road at the row where the road is 10
  // deep (its lowest pixel's bottom edge, row 32.5), and rises 8 rows; the student thinks it 20 deep.
  // Columns 40-49: a car above a strip of background three rows high, so its contact is not seen.
  const int bottom = static_cast<int>(std::floor((kH - 1) * 0.5 + kHeight * kFocal / 10.0));
  for (int v = bottom - 8; v <= bottom; ++v)
    for (int u = 20; u < 30; ++u) f.put(v, u, 20.0, kVehicleClass);
  for (int v = 28; v <= 34; ++v)
    for (int u = 40; u < 50; ++u) f.put(v, u, 20.0, v >= 32 ? kBackground : kVehicleClass);
  const torch::Tensor target = road_geometry_targets(f.points, f.classes);
  for (int v : {bottom - 8, bottom - 3, bottom})
    EXPECT_NEAR(target[v][25].item<double>(), 10.0, 1e-3) << "row " << v;
  EXPECT_EQ(target[30][45].item<double>(), 0.0);
}

TEST(RoadGeometryLoss, TooLittleRoadTeachesNothing) {
  Frame f;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) f.put(v, u, 10.0, v >= 47 && u < 20 ? kRoadClass : kBackground);  // 0.6 % road
  EXPECT_EQ(road_geometry_targets(f.points, f.classes).abs().sum().item<double>(), 0.0);
  torch::Tensor has;
  road_geometry_loss(f.points.view({1, 1, kH, kW, 3}), f.classes.view({1, 1, kH, kW}), RoadWeighting::kPerPixel, &has);
  EXPECT_EQ(has.item<double>(), 0.0);
}

// The escape a free plane fit allowed (lfg-street-8's first run): the road made a wall at one depth,
// which is a plane too. A road right in its nearer rows (36-47) and a wall beyond: RANSAC's plane,
// within 10 degrees of the camera's up axis, pulls the wall back onto the road. A road that is a wall
// all through fits no such plane, and the least-squares plane turned to 10 degrees gives it the
// targets of a road: deeper towards the horizon, 1.5-2x from the bottom row to row 30.
TEST(RoadGeometryLoss, ARoadMadeAWallIsPulledBackToARoad) {
  Frame f = flat_road();
  for (int v = 26; v < 36; ++v)
    for (int u = 0; u < kW; ++u) f.put(v, u, road_depth(36), kRoadClass);
  torch::Tensor target = road_geometry_targets(f.points, f.classes);
  // The wall's row 28 is at 0.2 of its road's depth; the targets bring it within 10 % (the wall's rows
  // next to the road are inliers of the fit and tilt it a little), the true rows within 2 %.
  for (int v : {28, 32}) EXPECT_NEAR(target[v][30].item<double>() / road_depth(v), 1.0, 0.1) << "row " << v;
  for (int v : {40, 47}) EXPECT_NEAR(target[v][30].item<double>() / road_depth(v), 1.0, 0.02) << "row " << v;

  for (int v = 26; v < kH; ++v)
    for (int u = 0; u < kW; ++u) f.put(v, u, 5.0, kRoadClass);
  target = road_geometry_targets(f.points, f.classes);
  const double bottom = target[47][30].item<double>(), higher = target[30][30].item<double>();
  ASSERT_GT(bottom, 0.0);
  EXPECT_GT(higher / bottom, 1.5);
  // A road seen 10 degrees off: the ratio a flat road has, within the tilt's reach.
  EXPECT_LT(higher / bottom, 2 * road_depth(30) / road_depth(47));
}

// A road that narrows to the horizon as on a dash camera (row v: 3 (v - 25) pixels wide, at most the
// image's width), right near the camera and at half its depth in its six farthest rows (63 of its 757
// pixels; the nearer half the plane is fitted to, rows 41-47, is right, so the targets are exact). Per
// pixel those rows weigh 63/757 of the loss; per row, 6 of the 22 rows.
TEST(RoadGeometryLoss, PerRowTheFarRoadWeighsAsMuchAsTheNearRoad) {
  Frame f = flat_road();
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      if (v < 26 || u >= 3 * (v - 25)) f.put(v, u, kFar, kBackground);
      else f.put(v, u, v <= 31 ? road_depth(v) / 2 : road_depth(v), kRoadClass);
    }
  const torch::Tensor points = f.points.view({1, 1, kH, kW, 3}), classes = f.classes.view({1, 1, kH, kW});
  const double per_pixel = road_geometry_loss(points, classes, RoadWeighting::kPerPixel, nullptr).item<double>();
  const double per_row = road_geometry_loss(points, classes, RoadWeighting::kPerRow, nullptr).item<double>();
  EXPECT_NEAR(per_pixel, 63 * std::log(2.0) / 757, 1e-4);
  EXPECT_NEAR(per_row, 6 * std::log(2.0) / 22, 1e-4);
}

}  // namespace
}  // namespace lfg::train
