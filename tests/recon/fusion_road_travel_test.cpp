// The camera's travel read off the road (recon/fusion/road_travel.h) on the analytic street: its camera
// rides 1.5 m over a chequered road, here 0.3 m a frame. A camera whose refined steps are 0.4 of the way
// (lfg-street-11's on kitti-seq1, its far depth squeezed) gets each window's steps back from the road's
// flow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "recon/fusion/road_travel.h"
#include "recon/semantics.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

Eigen::Vector3f centre(const PredictedFrame& f) { return f.cam_to_world.topRightCorner<3, 1>(); }

// The street at a street student's size (448 x 256, a 73-degree lens), cut into observed windows of
// three frames (one predicted frame each) in their own random similarity, every camera's step from its
// window's first camera shortened to SHORTEN (the depth stays exact: the travel's unit is the camera's
// height as the chain measures it, which a squeezed depth would move). Returns the true
// steps (window units) of every frame.
Prediction shortened_windows(float shorten, std::vector<Eigen::Vector3f>& true_steps) {
  test::FixtureScene world;
  world.width = 448;
  world.height = 256;
  world.K = {300, 300, 223.5f, 127.5f};
  world.speed = 3;
  test::WindowCut cut;
  cut.size = 3;
  cut.stride = 2;
  cut.future = 1;
  Prediction p = test::cut_into_windows(world.render(), cut);
  Eigen::Vector3f first = Eigen::Vector3f::Zero();
  for (PredictedFrame& f : p.frames) {
    if (&f == &p.frames.front() || f.window != (&f - 1)->window) first = centre(f);
    true_steps.push_back(centre(f) - first);
    f.cam_to_world.topRightCorner<3, 1>() = first + shorten * (centre(f) - first);
    update_world_points(f);
  }
  return p;
}

// What the flow of this chequered road allows, measured: each window's travel within 6.4 % of the
// truth (its corners repeat every metre, and DIS follows a repeating corner less well than kitti-seq1's
// asphalt, where the pairs of one window agree within 5 %), the clip's median within 1 %.
constexpr double kWindowTolerance = 0.08;

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(RoadTravel, TheRoadGivesBackTheStepsARefinementShortened) {
  std::vector<Eigen::Vector3f> truth;
  Prediction p = shortened_windows(0.4f, truth);
  const RoadTravelReport report = apply_road_travel(p);
  ASSERT_EQ(report.windows, p.num_windows());
  EXPECT_EQ(report.measured, report.windows);
  EXPECT_EQ(report.changed, report.windows);
  for (int w = 0; w < p.num_windows(); ++w) EXPECT_NEAR(report.factor[w], 2.5, 2.5 * kWindowTolerance) << "window " << w;
  EXPECT_NEAR(median_of(report.factor), 2.5, 0.025);
  for (size_t k = 0; k < p.frames.size(); ++k) {
    const PredictedFrame& f = p.frames[k];
    const Eigen::Vector3f first = centre(*p.window_frames(f.window).front());
    // The predicted frame as well as the observed ones.
    EXPECT_LE((centre(f) - first - truth[k]).norm(), kWindowTolerance * truth[k].norm() + 1e-6) << "frame " << k;
    const Eigen::Vector4f local(f.local_points[0], f.local_points[1], f.local_points[2], 1);
    EXPECT_LT(((f.cam_to_world * local).head<3>() - Eigen::Map<const Eigen::Vector3f>(&f.world_points[0])).norm(), 1e-3);
  }
  const nlohmann::json recorded = nlohmann::json::parse(p.options);
  EXPECT_EQ(recorded["travel"], "road");
  EXPECT_EQ(recorded["road_travel"]["measured"], report.measured);
  ASSERT_EQ(recorded["road_travel"]["factor"].size(), report.factor.size());
  EXPECT_DOUBLE_EQ(recorded["road_travel"]["factor"][0].get<double>(), report.factor[0]);
}

TEST(RoadTravel, StepsThatAgreeWithTheRoadStayWithinItsNoise) {
  std::vector<Eigen::Vector3f> truth;
  Prediction p = shortened_windows(1.0f, truth);
  const RoadTravelReport report = apply_road_travel(p);
  EXPECT_EQ(report.measured, report.windows);
  EXPECT_NEAR(median_of(report.factor), 1.0, 0.01);
  for (size_t k = 0; k < p.frames.size(); ++k) {
    const Eigen::Vector3f first = centre(*p.window_frames(p.frames[k].window).front());
    EXPECT_LE((centre(p.frames[k]) - first - truth[k]).norm(), kWindowTolerance * truth[k].norm() + 1e-6) << "frame " << k;
  }
}

TEST(RoadTravel, AWindowWithoutRoadTakesTheClipsMedian) {
  std::vector<Eigen::Vector3f> truth;
  Prediction p = shortened_windows(0.4f, truth);
  for (PredictedFrame& f : p.frames) {
    if (f.window != 1) continue;
    for (size_t i = 0; i < p.pixels(); ++i)
      if (f.label(i) == static_cast<uint8_t>(SemanticClass::Road)) {
        f.semantics[i * kNumClasses + static_cast<int>(SemanticClass::Road)] = 0;
        f.semantics[i * kNumClasses + static_cast<int>(SemanticClass::Background)] = 1;
      }
  }
  const RoadTravelReport report = apply_road_travel(p);
  EXPECT_EQ(report.measured, report.windows - 1);
  EXPECT_EQ(report.changed, report.windows);
  EXPECT_TRUE(std::isnan(report.factor[1]));
  EXPECT_TRUE(nlohmann::json::parse(p.options)["road_travel"]["factor"][1].is_null());
  const std::vector<const PredictedFrame*> w1 = p.window_frames(1);
  const Eigen::Vector3f step = centre(*w1[1]) - centre(*w1[0]);
  size_t k = 0;
  while (&p.frames[k] != w1[1]) ++k;
  EXPECT_LE((step - truth[k]).norm(), kWindowTolerance * truth[k].norm());
}

}  // namespace
}  // namespace lfg::fusion
