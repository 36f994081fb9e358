// Geometric motion (recon/fusion/geometric_motion.h) on the analytic street with known answers: exact
// flow from the truth (each pixel's point moved by its box's velocity, seen from the next camera), so
// what is tested is the rule, the road's depth and the tracks, not OpenCV's flow.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <map>
#include <random>
#include <set>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/filters.h"
#include "recon/fusion/geometric_motion.h"
#include "recon/fusion/ground_height.h"
#include "recon/fusion/road_contact_depth.h"
#include "recon/semantics.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

using test::FixtureBox;
using test::FixtureScene;

// Straight ahead at 10 m/s, 1.5 m above the road: a car beside the camera at its speed (instance 1),
// a parked car on the other side (2), a pedestrian crossing at 1.5 m/s (3) and a building (4).
FixtureScene street() {
  FixtureScene w;
  w.speed = 10;
  w.drift = 0;
  w.turn_rate = 0;
  w.boxes = {
      {{-3.0f, -0.8f, 6}, {0.9f, 0.8f, 2.0f}, {0, 0, 10}, 1, 1},
      {{3.0f, -0.8f, 14}, {0.9f, 0.8f, 2.0f}, {0, 0, 0}, 1, 2},
      {{-4.0f, -0.9f, 20}, {0.4f, 0.9f, 0.4f}, {1.5f, 0, 0}, 2, 3},
      {{7.0f, -3.0f, 30}, {2.0f, 3.0f, 4.0f}, {0, 0, 0}, 6, 4},
  };
  return w;
}

// The true flow from frame K to K+1; BAD_SHARE of the pixels get a random flow of up to 8 px that the
// forward-backward check let through.
FlowField true_flow(const FixtureScene& w, const Prediction& gt, int k, float bad_share, std::mt19937& rng) {
  const PredictedFrame& a = gt.frames[k];
  const PredictedFrame& b = gt.frames[k + 1];
  const float dt = static_cast<float>(b.time - a.time);
  const Eigen::Matrix4f to_b = b.cam_to_world.inverse();
  FlowField f{cv::Mat(gt.height, gt.width, CV_32FC2, cv::Scalar(0, 0)), cv::Mat::zeros(gt.height, gt.width, CV_8U)};
  std::uniform_real_distribution<float> unit(0, 1), wild(-8, 8);
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const size_t i = static_cast<size_t>(y) * gt.width + x;
      if (a.confidence[i] == 0) continue;  // sky
      Eigen::Vector3f p(&a.world_points[3 * i]);
      for (const FixtureBox& box : w.boxes)
        if (box.instance == a.instance[i]) p += box.velocity * dt;
      const Eigen::Vector3f q = to_b.topLeftCorner<3, 3>() * p + to_b.topRightCorner<3, 1>();
      if (!(q.z() > 0)) continue;
      cv::Vec2f flow(w.K.fx * q.x() / q.z() + w.K.cx - x, w.K.fy * q.y() / q.z() + w.K.cy - y);
      if (unit(rng) < bad_share) flow = {wild(rng), wild(rng)};
      f.flow.at<cv::Vec2f>(y, x) = flow;
      f.valid.at<uint8_t>(y, x) = 1;
    }
  return f;
}

struct Verdicts {
  std::map<int, double> moving_share;  // per box instance: of its pixels (all frames), the share called moving
  // Per frame, per moving region: the box instances whose pixels it holds.
  std::vector<std::vector<std::set<int>>> region_boxes;
};

// Geometric motion over the street; DEPTH_NOISE: relative Gaussian noise on every pixel's depth;
// ALONGSIDE_DEPTH: the factor on the depth of the car alongside (a model's mistake).
Verdicts run(float depth_noise, float bad_flow, const GeometricMotionOptions& options = {}, float alongside_depth = 1,
             const FixtureScene& w = street()) {
  const Prediction gt = w.render();
  Prediction noisy = gt;
  std::mt19937 rng(5);
  std::normal_distribution<float> normal(0, 1);
  for (auto& f : noisy.frames) {
    for (size_t i = 0; i < noisy.pixels(); ++i)
      if (f.confidence[i] > 0)
        Eigen::Map<Eigen::Vector3f>(&f.local_points[3 * i]) *=
            (1 + depth_noise * normal(rng)) * (f.instance[i] == 1 ? alongside_depth : 1.0f);
    update_world_points(f);
  }
  std::vector<std::vector<uint8_t>> keep(noisy.frames.size());
  FilterCounts counts;
  for (size_t k = 0; k < keep.size(); ++k) filter_frame(noisy.frames[k], noisy.width, noisy.height, {}, keep[k], counts);
  std::vector<double> times;
  for (const auto& f : noisy.frames) times.push_back(f.time);
  const auto result = geometric_motion(
      static_cast<int>(noisy.frames.size()),
      [&](int k) { return align_frame(noisy.frames[k], noisy.width, noisy.height, Sim3{}, keep[k]); },
      [&](int k, const cv::Mat&) { return true_flow(w, gt, k, bad_flow, rng); }, times, options);
  Verdicts v;
  std::map<int, std::pair<size_t, size_t>> seen;  // instance -> (moving, all)
  for (size_t k = 0; k < gt.frames.size(); ++k) {
    std::vector<uint8_t> moving(gt.pixels(), 0);
    v.region_boxes.emplace_back();
    for (const auto& r : result.moving[k]) {
      v.region_boxes.back().emplace_back();
      for (uint32_t i : r.pixels) {
        moving[i] = 1;
        if (gt.frames[k].instance[i] > 0) v.region_boxes.back().back().insert(gt.frames[k].instance[i]);
      }
    }
    for (size_t i = 0; i < gt.pixels(); ++i)
      if (const int id = gt.frames[k].instance[i]; id > 0) {
        seen[id].first += moving[i];
        ++seen[id].second;
      }
  }
  for (const auto& [id, s] : seen) v.moving_share[id] = static_cast<double>(s.first) / std::max<size_t>(s.second, 1);
  for (const auto& t : result.tracks)
    std::printf("[ geometric motion ] track %d: %s, frames %d-%d, %d steps (%d from the road), residual %.2f px, "
                "%.2f m/s: %s\n",
                t.id, kClassNames[t.label], t.first_frame, t.last_frame, t.steps, t.contact_steps, t.residual_px,
                t.speed_mps, t.moving ? "moving" : "still");
  return v;
}

TEST(GeometricMotion, TheRoadContactDepthOfABoxStandingOnThePlaneIsExact) {
  // The parked car's front face (z = 12 at t = 0) meets the road at row 47.5 + 120 * 1.5 / 12 = 62.5,
  // a pixel boundary: the bottom edge of its lowest pixel row, where the road depth is taken.
  const FixtureScene w = street();
  const Prediction gt = w.render();
  const PredictedFrame& f = gt.frames[0];
  std::vector<uint8_t> keep;
  FilterCounts counts;
  filter_frame(f, gt.width, gt.height, {}, keep, counts);
  const GroundFit fit = fit_ground(f, gt.width, gt.height, keep);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.height, 1.5, 1e-4);
  const RoadPlane plane{fit.normal.cast<float>(), static_cast<float>(fit.height)};
  std::vector<uint32_t> pixels;
  std::vector<uint8_t> labels(gt.pixels());
  for (size_t i = 0; i < gt.pixels(); ++i) {
    labels[i] = f.label(i);
    if (f.instance[i] == 2) pixels.push_back(static_cast<uint32_t>(i));
  }
  std::vector<float> depth(pixels.size(), 100.0f);  // a model that has no idea
  const int columns = road_contact_depth(pixels, gt.width, gt.height, labels.data(), plane, w.K, depth);
  ASSERT_GT(columns, 10);
  size_t front = 0;
  double worst_front = 0, worst = 0;
  for (size_t p = 0; p < pixels.size(); ++p) {
    const float truth = f.depth(pixels[p]);
    const double error = std::abs(depth[p] - truth) / truth;
    worst = std::max(worst, error);
    if (std::abs(truth - 12.0f) < 1e-4f) {
      ++front;
      worst_front = std::max(worst_front, error);
    }
  }
  std::printf("[ road contact ] %d columns on the road; front face (%zu pixels) within %.2g of its depth, the "
              "side face within %.3f (its foot lies inside a pixel row)\n", columns, front, worst_front, worst);
  ASSERT_GT(front, 50u);
  EXPECT_LT(worst_front, 1e-4);
  EXPECT_LT(worst, 0.05);
}

TEST(GeometricMotion, ACarBesideTheCameraAtItsSpeedMovesTheParkedCarDoesNotThePedestrianDoes) {
  const Verdicts v = run(0, 0);
  EXPECT_GT(v.moving_share.at(1), 0.9) << "the car alongside at the camera's speed (no flow of its own)";
  EXPECT_EQ(v.moving_share.at(2), 0.0) << "the parked car";
  EXPECT_GT(v.moving_share.at(3), 0.9) << "the pedestrian crossing";
  EXPECT_EQ(v.moving_share.at(4), 0.0) << "the building (not a candidate)";
}

TEST(GeometricMotion, TheDecisionsHoldWithDepthNoiseAndAFifthOfTheFlowBad) {
  const Verdicts v = run(0.02f, 0.2f);
  EXPECT_GT(v.moving_share.at(1), 0.9);
  EXPECT_LT(v.moving_share.at(2), 0.01);
  EXPECT_GT(v.moving_share.at(3), 0.8);
}

TEST(GeometricMotion, TheRoadPutsACarThatTheModelSeesFarAwayBesideTheCamera) {
  // A still image of a car is what a far static thing makes too: with the model's depth 100x too far,
  // the car alongside passes for still; standing on the road, it is near, and moving.
  GeometricMotionOptions model_depth;
  model_depth.road_contact = false;
  EXPECT_LT(run(0, 0, model_depth, 100).moving_share.at(1), 0.1);
  EXPECT_GT(run(0, 0, {}, 100).moving_share.at(1), 0.9);
}

// A car alongside with a roof box (instance 5, set 0.4 m further out and 1 m back, so the depth cut
// parts it from the car: 19 % deeper where their sides meet in the image, 25 % where their backs do) is
// one moving object: one region a frame holding both. Without the parts rule (a depth ratio of 1), two.
TEST(GeometricMotion, TheDepthCutsPartsOfOneMovingCarAreOneObject) {
  FixtureScene w = street();
  w.boxes.push_back({{-3.2f, -1.9f, 6.4f}, {0.7f, 0.3f, 1.4f}, {0, 0, 10}, 1, 5});
  // Per frame where both move: how many moving regions hold pixels of the car or its roof box.
  auto regions_of_the_car = [](const Verdicts& v) {
    std::vector<int> counts;
    for (const auto& regions : v.region_boxes) {
      int holding = 0;
      bool car = false, roof = false;
      for (const auto& boxes : regions) {
        car = car || boxes.count(1);
        roof = roof || boxes.count(5);
        holding += boxes.count(1) || boxes.count(5);
      }
      if (car && roof) counts.push_back(holding);
    }
    return counts;
  };
  const Verdicts merged = run(0, 0, {}, 1, w);
  EXPECT_GT(merged.moving_share.at(1), 0.9);
  EXPECT_GT(merged.moving_share.at(5), 0.9);
  const std::vector<int> one = regions_of_the_car(merged);
  EXPECT_GE(one.size(), 10u) << "the car and its roof box moving together in most of the 12 frames";
  EXPECT_EQ(one, std::vector<int>(one.size(), 1));
  GeometricMotionOptions apart;
  apart.part_depth_ratio = 1;
  const std::vector<int> two = regions_of_the_car(run(0, 0, apart, 1, w));
  EXPECT_GE(two.size(), 10u);
  EXPECT_EQ(two, std::vector<int>(two.size(), 2));
}

}  // namespace
}  // namespace lfg::fusion
