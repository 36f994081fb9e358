// Moving objects: separation on ground-truth motion masks, rigid tracks, and geometric motion for a
// prediction without a motion head, against the analytic street.
#include <gtest/gtest.h>

#include <map>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/fuse.h"
#include "recon/semantics.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

using test::FixtureBox;
using test::FixtureScene;

const FixtureBox& box(const FixtureScene& w, int instance) {
  for (const auto& b : w.boxes)
    if (b.instance == instance) return b;
  throw std::runtime_error("no box");
}

// Index of the instance whose first pose lies closest to a box's centre at that time.
int instance_near(const Scene4D& s, const Sim3& to_truth, const FixtureBox& b) {
  int best = -1;
  double best_d = 1e9;
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const auto& inst = s.instances[i];
    const Eigen::Vector3d c = to_truth(inst.object_to_world[0].topRightCorner<3, 1>().cast<double>());
    const double d = (c - b.center(inst.times[0]).cast<double>()).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best_d < 3.0 ? best : -1;  // the first pose is the centroid of the visible side
}

// RMS error of an instance's displacement since its frame `from` against the box's true motion (m).
double displacement_error(const DynamicInstance& inst, const Sim3& to_truth, const FixtureBox& b, size_t from = 0) {
  const Eigen::Vector3d o0 = to_truth(inst.object_to_world[from].topRightCorner<3, 1>().cast<double>());
  double sum = 0;
  for (size_t k = from; k < inst.times.size(); ++k) {
    // The object's origin (its first centroid) moved with it, so its path is the box's path.
    const Eigen::Vector3d o = to_truth(inst.object_to_world[k].topRightCorner<3, 1>().cast<double>());
    const Eigen::Vector3d truth = (b.velocity * static_cast<float>(inst.times[k] - inst.times[from])).cast<double>();
    sum += ((o - o0) - truth).squaredNorm();
  }
  return std::sqrt(sum / (inst.times.size() - from));
}

TEST(FusionDynamic, GroundTruthMasksGiveOneTrackedInstancePerMovingObject) {
  FixtureScene world;  // at twice the default resolution: a pixel is 4 cm wide at 10 m
  world.width = 320;
  world.height = 192;
  world.K = {240, 240, 159.5f, 95.5f};
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> truth;
  const Prediction windows = test::cut_into_windows(gt, {6, 4, 0, 0, 0, 21}, &truth);
  FuseReport report;
  FuseOptions options;
  options.motion = MotionSource::Model;  // the ground truth's motion masks
  const Scene4D scene = fuse_prediction(windows, options, &report);
  EXPECT_EQ(report.motion_source, "model");
  const Sim3 to_truth = test::scene_to_truth(scene, truth);
  ASSERT_EQ(scene.instances.size(), 2u);
  const int car = instance_near(scene, to_truth, box(world, 4));
  const int walker = instance_near(scene, to_truth, box(world, 5));
  ASSERT_GE(car, 0);
  ASSERT_GE(walker, 0);
  ASSERT_NE(car, walker);
  EXPECT_EQ(scene.instances[car].label, static_cast<uint8_t>(SemanticClass::Vehicle));
  EXPECT_EQ(scene.instances[walker].label, static_cast<uint8_t>(SemanticClass::Person));
  EXPECT_EQ(scene.instances[car].times.size(), 12u);  // seen in every frame, one instance
  const double car_err = displacement_error(scene.instances[car], to_truth, box(world, 4));
  const double walker_err = displacement_error(scene.instances[walker], to_truth, box(world, 5));
  // The pedestrian comes out from behind the parked car: its first three frames see only part of it,
  // which biases those steps (the model has nothing to match the new part to); once it is in full
  // view its motion is tracked as well as the car's.
  const double walker_visible_err = displacement_error(scene.instances[walker], to_truth, box(world, 5), 3);
  // The car moves 8.8 m over the clip, the pedestrian 2.1 m while seen.
  EXPECT_LT(car_err, 0.05);
  EXPECT_LT(walker_err, 0.35);
  EXPECT_LT(walker_visible_err, 0.05);
  // The rotation stays the identity for boxes that only translate (Frobenius 0.04 ~ 1.6 degrees).
  for (const auto& m : scene.instances[car].object_to_world)
    EXPECT_LT((m.topLeftCorner<3, 3>() - Eigen::Matrix3f::Identity()).norm(), 0.04f);
  // Each observed frame has its moving points, all assigned to an instance.
  size_t frames = 0, unassigned = 0, points = 0;
  for (const auto& d : scene.dynamic_frames) {
    frames += !d.is_future;
    points += d.points.size();
    for (int id : d.instance) unassigned += id < 0;
  }
  EXPECT_EQ(frames, 12u);
  EXPECT_LT(unassigned, points / 50);
  // The parked car stays in the static cloud.
  const FixtureBox& parked = box(world, 1);
  size_t on_parked = 0;
  for (const auto& p : scene.static_cloud.position)
    if (((to_truth(p.cast<double>()).cast<float>() - parked.center0).cwiseAbs() - parked.half).maxCoeff() < 0.05f) ++on_parked;
  EXPECT_GT(on_parked, 200u);
  std::printf("[ dynamic ] trajectory RMS error: car %.4f m (moves 8.8 m), pedestrian %.4f m (%.4f m once in full view), "
              "%zu parked-car static points\n", car_err, walker_err, walker_visible_err, on_parked);
}

TEST(FusionDynamic, BothMeansGeometricMotionWithoutAMotionHead) {
  FixtureScene world;
  world.width = 320;
  world.height = 192;
  world.K = {240, 240, 159.5f, 95.5f};
  std::vector<Eigen::Matrix4f> truth;
  Prediction windows = test::cut_into_windows(world.render(), {6, 4, 0, 0, 0, 23}, &truth);
  for (auto& f : windows.frames) f.motion.clear();
  FuseReport report;
  FuseOptions options;
  options.motion = MotionSource::Both;
  const Scene4D scene = fuse_prediction(windows, options, &report);
  EXPECT_EQ(report.motion_source, "geometric");
  const Sim3 to_truth = test::scene_to_truth(scene, truth);
  for (const auto& t : report.motion_tracks)
    std::printf("[ dynamic ] geometric track %d: %s, frames %d-%d, residual %.2f px, %.2f m/s, %s\n", t.id,
                kClassNames[t.label], t.first_frame, t.last_frame, t.residual_px, t.speed_mps, t.moving ? "moving" : "still");
  // OpenCV's flow of the flat-coloured boxes: the crossing pedestrian is found, the parked car is not.
  // The car ahead pulls away along the line of sight (0.47 m/s across it, under the 1 m/s floor: what
  // the rule cannot see, geometric_motion.h), so it stays static.
  const int walker = instance_near(scene, to_truth, box(world, 5));
  ASSERT_GE(walker, 0);
  EXPECT_EQ(scene.instances[walker].label, static_cast<uint8_t>(SemanticClass::Person));
  for (const auto& inst : scene.instances) {
    const Eigen::Vector3d c = to_truth(inst.object_to_world[0].topRightCorner<3, 1>().cast<double>());
    EXPECT_GT((c - box(world, 1).center0.cast<double>()).norm(), 2.0) << "an instance on the parked car";
  }
}

}  // namespace
}  // namespace lfg::fusion
