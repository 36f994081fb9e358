// The observed frames' depth from the road (recon/fusion/road_depth.h) on the analytic street, whose
// camera rides 1.5 m over a flat road with box cars standing on it: a model that squeezes the far
// scene near gets its road back exactly and its cars at the depth of their feet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "recon/fusion/road_depth.h"
#include "recon/semantics.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

// The street students' fault on real frames: right near the camera, squeezed beyond 8 m.
float squeezed(float z) { return z <= 8 ? z : 8 * std::sqrt(z / 8); }

TEST(RoadDepth, ASqueezedRoadIsPutBackOnItsPlaneAndTheCarsOnTheirFeet) {
  const test::FixtureScene world;
  const Prediction gt = world.render();
  Prediction p;
  p.width = gt.width;
  p.height = gt.height;
  p.observed = 1;
  p.future = 1;
  p.frames = {gt.frames[0], gt.frames[0]};
  p.frames[1].is_future = true;
  for (PredictedFrame& f : p.frames) {
    for (size_t i = 0; i < p.pixels(); ++i) {
      const float z = f.local_points[i * 3 + 2], s = squeezed(z) / z;
      for (int c = 0; c < 3; ++c) f.local_points[i * 3 + c] *= s;
    }
    update_world_points(f);
  }
  const Prediction model = p;

  const RoadDepthReport report = apply_road_depth(p);
  EXPECT_EQ(report.frames, 1);
  EXPECT_EQ(report.frames_with_road, 1);
  const PredictedFrame& truth = gt.frames[0];
  const PredictedFrame& fixed = p.frames[0];
  double worst_road = 0;
  std::vector<double> car_errors;
  size_t road = 0, far_road = 0;
  for (size_t i = 0; i < p.pixels(); ++i) {
    const float z = truth.depth(i);
    const double error = std::abs(fixed.depth(i) - z) / z;
    switch (static_cast<SemanticClass>(truth.label(i))) {
      case SemanticClass::Road:
        ++road;
        far_road += z > 12;
        worst_road = std::max(worst_road, error);
        break;
      case SemanticClass::Vehicle:
      case SemanticClass::Person:
        if (z > 8) car_errors.push_back(error);
        break;
      default:
        EXPECT_EQ(fixed.depth(i), model.frames[0].depth(i)) << "pixel " << i << " is neither road nor a car";
    }
    // Each pixel moves along its own ray, and the world points follow.
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(fixed.local_points[i * 3 + c] / fixed.depth(i), truth.local_points[i * 3 + c] / z, 1e-5);
  }
  ASSERT_GT(far_road, 500u);  // the road at 12 m and beyond, squeezed to 9.8 m and less
  EXPECT_EQ(report.road_pixels, road);
  EXPECT_LT(worst_road, 1e-3);
  ASSERT_GT(car_errors.size(), 200u);
  std::nth_element(car_errors.begin(), car_errors.begin() + car_errors.size() / 2, car_errors.end());
  EXPECT_LT(car_errors[car_errors.size() / 2], 0.02);  // a box's side faces meet the road inside a pixel row
  const Eigen::Vector4f local(fixed.local_points[0], fixed.local_points[1], fixed.local_points[2], 1);
  EXPECT_LT(((fixed.cam_to_world * local).head<3>() - Eigen::Map<const Eigen::Vector3f>(&fixed.world_points[0])).norm(), 1e-4);

  EXPECT_EQ(p.frames[1].local_points, model.frames[1].local_points);  // a predicted frame keeps the model's
  EXPECT_EQ(nlohmann::json::parse(p.options)["depth"], "road");
}

TEST(RoadDepth, FramesWithoutSemanticsAreLeftAsTheyAre) {
  const test::FixtureScene world;
  Prediction p = world.render();
  for (PredictedFrame& f : p.frames) f.semantics.clear();
  const Prediction before = p;
  const RoadDepthReport report = apply_road_depth(p);
  EXPECT_EQ(report.frames, 0);
  for (size_t k = 0; k < p.frames.size(); ++k) EXPECT_EQ(p.frames[k].local_points, before.frames[k].local_points);
}

}  // namespace
}  // namespace lfg::fusion
