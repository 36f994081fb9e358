// Predicted-versus-observed object poses on a hand-made instance with known offsets.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "recon/fusion/prediction_error.h"

using namespace lfg;

namespace {

Eigen::Matrix4f pose(const Eigen::Vector3f& t, float yaw_deg = 0) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisf(yaw_deg * float(M_PI) / 180, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  m.topRightCorner<3, 1>() = t;
  return m;
}

PredictedPose predicted(int frame, int from, const Eigen::Matrix4f& p) {
  PredictedPose out;
  out.frame_index = frame;
  out.time = 0.1 * frame;
  out.predicted_from = from;
  out.object_to_world = p;
  return out;
}

}  // namespace

TEST(FusionPredictionError, ComparesPredictedPosesWithTheObservedOnesOfTheSameFrame) {
  Scene4D scene;
  DynamicInstance car;
  car.id = 7;
  for (int f = 0; f < 6; ++f) {  // observed: one metre per frame along x
    car.frame_index.push_back(f);
    car.times.push_back(0.1 * f);
    car.object_to_world.push_back(pose({float(f), 0, 0}));
    car.is_future.push_back(false);
  }
  car.predicted = {predicted(3, 2, pose({3.5f, 0, 0})),         // 0.5 ahead, horizon 1
                   predicted(4, 2, pose({4, 0.3f, 0}, 10)),      // 0.3 aside and turned 10 degrees, horizon 2
                   predicted(4, 3, pose({4, 0, 0})),             // exact, horizon 1
                   predicted(7, 5, pose({9, 0, 0}))};            // frame 7 never observed: not compared
  DynamicInstance unseen;
  unseen.id = 3;
  unseen.frame_index = {0};
  unseen.times = {0};
  unseen.object_to_world = {pose({0, 5, 0})};
  unseen.is_future = {false};
  scene.instances = {car, unseen};

  const fusion::PredictionErrorReport r = fusion::instance_prediction_errors(scene);
  ASSERT_EQ(r.instances.size(), 1u);  // the instance without predictions is not listed
  EXPECT_EQ(r.instances[0].instance_id, 7);
  EXPECT_EQ(r.all.pairs, 3);
  EXPECT_NEAR(r.all.mean_translation, (0.5 + 0.3 + 0.0) / 3, 1e-6);
  EXPECT_NEAR(r.all.max_translation, 0.5, 1e-6);
  EXPECT_NEAR(r.all.mean_rotation_deg, 10.0 / 3, 1e-3);
  ASSERT_EQ(r.horizons.size(), 2u);
  EXPECT_EQ(r.horizons[0].horizon, 1);
  EXPECT_EQ(r.horizons[0].stats.pairs, 2);
  EXPECT_NEAR(r.horizons[0].stats.mean_translation, 0.25, 1e-6);
  EXPECT_NEAR(r.horizons[0].stats.mean_rotation_deg, 0.0, 1e-3);
  EXPECT_EQ(r.horizons[1].horizon, 2);
  EXPECT_EQ(r.horizons[1].stats.pairs, 1);
  EXPECT_NEAR(r.horizons[1].stats.mean_translation, 0.3, 1e-6);
  EXPECT_NEAR(r.horizons[1].stats.mean_rotation_deg, 10.0, 1e-3);
}

TEST(FusionPredictionError, NoPredictedPosesGiveAnEmptyReport) {
  const fusion::PredictionErrorReport r = fusion::instance_prediction_errors(Scene4D{});
  EXPECT_TRUE(r.instances.empty());
  EXPECT_TRUE(r.horizons.empty());
  EXPECT_EQ(r.all.pairs, 0);
}
