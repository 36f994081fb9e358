// Moving objects: separation on ground-truth motion masks, rigid tracks, and the geometric fallback
// for a prediction without a motion head, against the analytic street.
#include <gtest/gtest.h>

#include <map>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/motion_fallback.h"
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
  const Scene4D scene = fuse_prediction(windows, {}, &report);
  EXPECT_EQ(report.motion_source, "motion head");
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

struct FallbackScore {
  double iou = 0, car_recall = 0, walker_recall = 0;
  size_t parked_flagged = 0, parked = 0;
};

// The geometric fallback on exact geometry without motion maps (and without semantics if asked).
FallbackScore score_fallback(bool semantics) {
  FixtureScene world;  // twice the default resolution, so the 0.8 m wide pedestrian is 10 pixels wide at 20 m
  world.width = 320;
  world.height = 192;
  world.K = {240, 240, 159.5f, 95.5f};
  Prediction gt = world.render();
  std::vector<uint8_t> truth_moving;
  for (auto& f : gt.frames) {
    for (float m : f.motion) truth_moving.push_back(m > 0.5f);
    f.motion.clear();  // plain pi3: no motion head
    if (!semantics) f.semantics.clear();
  }
  const FilterOptions filter;
  std::vector<double> times;
  for (const auto& f : gt.frames) times.push_back(f.time);
  FilteredFrames filtered(gt, filter);
  auto frame = [&](int k) { return align_frame(gt.frames[k], gt.width, gt.height, Sim3{}, filtered.keep(gt.frames[k])); };
  const auto result = geometric_motion(static_cast<int>(gt.frames.size()), frame, times, {});
  FallbackScore s;
  size_t inter = 0, uni = 0, object_pixels[2] = {0, 0}, object_found[2] = {0, 0};
  const size_t n = gt.pixels();
  for (size_t k = 0; k < gt.frames.size(); ++k) {
    const AlignedFrame a = frame(static_cast<int>(k));
    std::vector<uint8_t> pred(n, 0);
    for (uint32_t i : result.moving_pixels[k]) pred[i] = 1;
    for (size_t i = 0; i < n; ++i) {
      if (!a.keep[i]) continue;
      const bool t = truth_moving[k * n + i];
      inter += t && pred[i];
      uni += t || pred[i];
      const int id = gt.frames[k].instance[i];
      s.parked += id == 1;
      s.parked_flagged += id == 1 && pred[i];
      if (id == 4 || id == 5) {
        ++object_pixels[id == 5];
        object_found[id == 5] += pred[i];
      }
    }
  }
  s.iou = static_cast<double>(inter) / std::max<size_t>(uni, 1);
  s.car_recall = static_cast<double>(object_found[0]) / std::max<size_t>(object_pixels[0], 1);
  s.walker_recall = static_cast<double>(object_found[1]) / std::max<size_t>(object_pixels[1], 1);
  std::printf("[ fallback%s ] IoU %.3f with the true moving masks (recall car %.3f, pedestrian %.3f), %zu of %zu parked-car pixels flagged\n",
              semantics ? " with semantics" : ", geometry only", s.iou, s.car_recall, s.walker_recall, s.parked_flagged, s.parked);
  return s;
}

TEST(FusionDynamic, GeometricFallbackFindsMovingObjectsAndKeepsParkedCarsStatic) {
  const FallbackScore with = score_fallback(true);
  EXPECT_GT(with.iou, 0.85);
  EXPECT_GT(with.walker_recall, 0.8);
  ASSERT_GT(with.parked, 1000u);
  EXPECT_EQ(with.parked_flagged, 0u);
  const FallbackScore without = score_fallback(false);
  EXPECT_GT(without.iou, 0.6);
  EXPECT_LT(without.parked_flagged, without.parked / 100);
}

TEST(FusionDynamic, FuseUsesTheFallbackWithoutAMotionHead) {
  FixtureScene world;
  world.width = 320;
  world.height = 192;
  world.K = {240, 240, 159.5f, 95.5f};
  Prediction windows = test::cut_into_windows(world.render(), {6, 4, 0, 0, 0, 23});
  for (auto& f : windows.frames) f.motion.clear();
  FuseReport report;
  const Scene4D scene = fuse_prediction(windows, {}, &report);
  EXPECT_EQ(report.motion_source, "geometry (no motion head)");
  EXPECT_EQ(scene.instances.size(), 2u);
}

}  // namespace
}  // namespace lfg::fusion
