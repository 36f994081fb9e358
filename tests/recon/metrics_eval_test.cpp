// Metrics on hand-computed cases, ground truth scored against itself, and known perturbations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "recon/error.h"
#include "recon/metrics/evaluate.h"
#include "recon/synth/world.h"

using namespace lfg;
using namespace lfg::metrics;

namespace {

constexpr int kNone = static_cast<int>(DepthAlignment::None);
constexpr int kMedian = static_cast<int>(DepthAlignment::MedianScale);
constexpr int kScaleShift = static_cast<int>(DepthAlignment::ScaleShift);

const Prediction& ground_truth() {
  static const Prediction gt = [] {
    SynthOptions o;
    o.seed = 21;
    o.frames = 12;
    o.width = 98;
    o.height = 56;
    return render_synthetic_clip(o).gt;
  }();
  return gt;
}

// The ground truth as a prediction: two 6-frame windows of 3 observed + 3 future frames (0-5, 6-11).
Prediction as_prediction(const Prediction& gt) {
  Prediction p = gt;
  p.kind = Prediction::Kind::Prediction;
  p.observed = 3;
  p.future = 3;
  for (size_t i = 0; i < p.frames.size(); ++i) {
    PredictedFrame& f = p.frames[i];
    f.window = static_cast<int>(i / 6);
    f.is_future = i % 6 >= 3;
    f.predicted_from = f.is_future ? static_cast<int>(i / 6 * 6 + 2) : -1;
    f.instance.clear();
    f.image.clear();
  }
  return p;
}

DepthScores depth_of(const std::vector<float>& pred, const std::vector<float>& gt, DepthAlignment a) {
  const DepthFit fit = fit_depth_alignment(a, pred, gt);
  DepthAccumulator acc;
  for (size_t i = 0; i < pred.size(); ++i) acc.add(pred[i], gt[i], fit);
  return acc.scores();
}

}  // namespace

TEST(MetricsDepth, HandComputedWithAndWithoutAlignment) {
  const DepthScores raw = depth_of({1, 2, 4}, {2, 4, 8}, DepthAlignment::None);
  EXPECT_NEAR(raw.abs_rel, 0.5, 1e-12);
  EXPECT_NEAR(raw.rmse, std::sqrt((1.0 + 4.0 + 16.0) / 3.0), 1e-12);
  EXPECT_EQ(raw.delta1, 0.0);
  const DepthScores median = depth_of({1, 2, 4}, {2, 4, 8}, DepthAlignment::MedianScale);
  EXPECT_NEAR(median.abs_rel, 0, 1e-12);
  EXPECT_EQ(median.delta1, 1.0);
  // gt = 2 d + 1 exactly: scale and shift recover it, a median scale (5/2) cannot.
  const DepthScores shift = depth_of({1, 2, 3}, {3, 5, 7}, DepthAlignment::ScaleShift);
  EXPECT_NEAR(shift.abs_rel, 0, 1e-9);
  EXPECT_NEAR(shift.rmse, 0, 1e-9);
  const DepthScores scale_only = depth_of({1, 2, 3}, {3, 5, 7}, DepthAlignment::MedianScale);
  // s = 5/2: aligned 2.5, 5, 7.5 -> AbsRel = (0.5/3 + 0 + 0.5/7)/3, delta1 all within 1.25.
  EXPECT_NEAR(scale_only.abs_rel, (0.5 / 3 + 0.5 / 7) / 3, 1e-9);
  EXPECT_NEAR(scale_only.rmse, std::sqrt(0.5 / 3), 1e-9);
  EXPECT_EQ(scale_only.delta1, 1.0);
}

TEST(MetricsDepth, MedianOfEvenCountAveragesTheMiddlePair) {
  const DepthFit fit = fit_depth_alignment(DepthAlignment::MedianScale, {1, 2, 3, 10}, {4, 4, 6, 6});
  EXPECT_NEAR(fit.scale, 5.0 / 2.5, 1e-12);
}

TEST(MetricsSegmentation, HandComputedConfusionMatrix) {
  ConfusionMatrix m;
  // road: 6 right, 2 predicted vehicle; vehicle: 3 right, 1 predicted road; nothing else present.
  for (int i = 0; i < 6; ++i) m.add(0, 0);
  for (int i = 0; i < 2; ++i) m.add(0, 1);
  for (int i = 0; i < 3; ++i) m.add(1, 1);
  m.add(1, 0);
  const SegmentationScores s = m.scores();
  EXPECT_NEAR(s.pa, 9.0 / 12.0, 1e-12);
  const double iou_road = 6.0 / (8 + 7 - 6), iou_vehicle = 3.0 / (4 + 5 - 3);
  EXPECT_NEAR(s.miou, (iou_road + iou_vehicle) / 2, 1e-12);
  EXPECT_NEAR(s.mdice, (2 * 6.0 / 15 + 2 * 3.0 / 9) / 2, 1e-12);
  EXPECT_NEAR(s.fwiou, (8 * iou_road + 4 * iou_vehicle) / 12, 1e-12);
  EXPECT_EQ(s.excluded_classes.size(), 5u);  // the five absent classes
  EXPECT_TRUE(std::isnan(s.iou[2]));
  EXPECT_LE(s.fwiou, s.pa);
  EXPECT_GE(s.mdice, s.miou);
}

TEST(MetricsMotion, PooledAndPerFrameIoU) {
  MotionAccumulator acc;
  const float pred1[4] = {0.9f, 0.9f, 0.1f, 0.1f}, gt1[4] = {1, 0, 0, 0};  // 1 / 2
  const float pred2[4] = {0, 0, 0, 0}, gt2[4] = {0, 0, 0, 0};              // both empty: 1
  const float pred3[4] = {0.6f, 0.6f, 0.6f, 0}, gt3[4] = {1, 1, 1, 1};     // 3 / 4
  acc.add_frame(pred1, gt1, 4);
  acc.add_frame(pred2, gt2, 4);
  acc.add_frame(pred3, gt3, 4);
  const MotionScores s = acc.scores();
  EXPECT_NEAR(s.iou, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(s.mean_frame_iou, (0.5 + 1 + 0.75) / 3, 1e-12);
}

TEST(MetricsTrajectory, UmeyamaRecoversAKnownSimilarity) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1, -2, 0.5);
  std::vector<Eigen::Vector3d> pred = {{0, 0, 0}, {1, 0, 0}, {2, 0.3, 0.1}, {3, 1, 0.2}, {4, 2, -0.1}}, gt;
  for (const auto& p : pred) gt.push_back(2.5 * (r * p) + t);
  const Sim3 sim = umeyama_sim3(pred, gt);
  EXPECT_NEAR(sim.scale, 2.5, 1e-9);
  EXPECT_NEAR((sim.rotation - r).norm(), 0, 1e-9);
  EXPECT_NEAR((sim.translation - t).norm(), 0, 1e-9);
}

TEST(MetricsTrajectory, SaddlePerturbationGivesTheHandComputedATE) {
  // GT on a unit square's corners in a plane; the prediction lifts two opposite corners by d and
  // lowers the others. By symmetry R = I and t = 0, s = 1 / (1 + d^2), and every residual has
  // squared length (1 - s)^2 + (s d)^2.
  const double d = 0.2;
  const std::vector<Eigen::Vector3d> gt = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const std::vector<Eigen::Vector3d> pred = {{1, 0, d}, {-1, 0, d}, {0, 1, -d}, {0, -1, -d}};
  const Sim3 sim = umeyama_sim3(pred, gt);
  const double s = 1 / (1 + d * d);
  EXPECT_NEAR(sim.scale, s, 1e-9);
  TrajectoryAccumulator acc;
  for (size_t i = 0; i < gt.size(); ++i) acc.add_residual(gt[i], sim.apply(pred[i]));
  EXPECT_NEAR(acc.scores().ate, std::sqrt((1 - s) * (1 - s) + s * s * d * d), 1e-9);
}

TEST(MetricsTrajectory, RelativePoseErrorOfKnownOffsets) {
  Eigen::Matrix4d g0 = Eigen::Matrix4d::Identity(), g1 = Eigen::Matrix4d::Identity();
  g1(2, 3) = 1.0;  // one metre forward
  Eigen::Matrix4d p1 = g1;
  p1(0, 3) = 0.1;  // 10 cm sideways drift
  p1.topLeftCorner<3, 3>() = Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const RelativeError e = relative_pose_error(g0, g1, g0, p1);
  EXPECT_NEAR(e.rotation_deg, 5.0, 1e-9);
  EXPECT_NEAR(e.translation, 0.1, 1e-9);
}

TEST(MetricsEval, GroundTruthAgainstItselfIsPerfect) {
  const Prediction& gt = ground_truth();
  const EvalReport r = evaluate(as_prediction(gt), gt, "pred.npz", "gt.npz");
  EXPECT_EQ(r.windows, 2);
  EXPECT_EQ(r.frames, 12);
  EXPECT_EQ(r.future_frames, 6);
  for (const ColumnScores* c : {&r.all, &r.observed, &r.future}) {
    for (int a : {kNone, kMedian, kScaleShift}) {
      ASSERT_TRUE(c->depth[a].valid);
      EXPECT_NEAR(c->depth[a].abs_rel, 0, 1e-5);
      EXPECT_NEAR(c->depth[a].rmse, 0, 1e-3);
      EXPECT_EQ(c->depth[a].delta1, 1.0);
    }
    EXPECT_NEAR(c->trajectory.ate, 0, 1e-4);
    EXPECT_NEAR(c->trajectory.rpe_rot_deg, 0, 1e-2);
    EXPECT_NEAR(c->trajectory.rpe_trans, 0, 1e-4);
    EXPECT_EQ(c->segmentation.pa, 1.0);
    EXPECT_EQ(c->segmentation.miou, 1.0);
    EXPECT_EQ(c->segmentation.mdice, 1.0);
    EXPECT_EQ(c->segmentation.fwiou, 1.0);
    EXPECT_EQ(c->motion.iou, 1.0);
  }
  EXPECT_EQ(r.future.frames, 6);
  EXPECT_EQ(r.observed.frames, 6);
  EXPECT_EQ(r.future.trajectory.pairs, 6);    // 2->3, 3->4, 4->5 in each window
  EXPECT_EQ(r.observed.trajectory.pairs, 4);  // 0->1, 1->2 in each window
  EXPECT_TRUE(r.notes.empty());
}

TEST(MetricsEval, DepthScaledByTenPercentIsAnErrorOnlyWithoutAlignment) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  for (auto& f : p.frames)
    for (float& v : f.local_points) v *= 1.1f;
  const EvalReport r = evaluate(p, gt, "pred.npz", "gt.npz");
  EXPECT_NEAR(r.all.depth[kNone].abs_rel, 0.1, 1e-5);
  EXPECT_EQ(r.all.depth[kNone].delta1, 1.0);
  EXPECT_NEAR(r.all.depth[kMedian].abs_rel, 0, 1e-5);
  EXPECT_NEAR(r.all.depth[kScaleShift].abs_rel, 0, 1e-4);
  // RMSE without alignment is 0.1 times the RMS of valid ground-truth depth.
  double sq = 0;
  int64_t n = 0;
  for (const auto& f : gt.frames)
    for (size_t px = 0; px < f.confidence.size(); ++px)
      if (f.confidence[px] > 0) sq += double(f.depth(px)) * f.depth(px), ++n;
  EXPECT_EQ(r.all.depth[kNone].pixels, n);
  EXPECT_NEAR(r.all.depth[kNone].rmse, 0.1 * std::sqrt(sq / n), 1e-3 * std::sqrt(sq / n));
}

TEST(MetricsEval, TrajectoryShiftedAndScaledIsAbsorbedByTheSim3Fit) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  for (auto& f : p.frames) {
    f.cam_to_world.topRightCorner<3, 1>() = 0.5f * f.cam_to_world.topRightCorner<3, 1>() + Eigen::Vector3f(3, -1, 2);
  }
  const EvalReport r = evaluate(p, gt, "pred.npz", "gt.npz");
  EXPECT_NEAR(r.all.trajectory.ate, 0, 1e-4);
  EXPECT_NEAR(r.all.trajectory.rpe_trans, 0, 1e-4);
  // Moving one frame 1 m sideways is not absorbed.
  Prediction q = as_prediction(gt);
  q.frames[4].cam_to_world(0, 3) += 1.0f;
  const EvalReport rq = evaluate(q, gt, "pred.npz", "gt.npz");
  EXPECT_GT(rq.all.trajectory.ate, 0.1);
  EXPECT_GT(rq.future.trajectory.ate, rq.all.trajectory.ate);  // the offset frame is a future frame
}

TEST(MetricsEval, ObservedAndFutureColumnsScoreOnlyTheirFrames) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  for (auto& f : p.frames)
    if (f.is_future)
      for (float& v : f.motion) v = 1.0f - v;  // every future motion pixel wrong, observed ones right
  const EvalReport r = evaluate(p, gt, "pred.npz", "gt.npz");
  EXPECT_EQ(r.observed.motion.iou, 1.0);
  EXPECT_EQ(r.future.motion.iou, 0.0);
  EXPECT_GT(r.all.motion.iou, 0.0);
  EXPECT_LT(r.all.motion.iou, 1.0);
  const nlohmann::json j = report_json(r);
  EXPECT_EQ(j["columns"]["observed"]["motion"]["iou"], 1.0);
  EXPECT_NE(report_table(r).find("observed"), std::string::npos);
}

TEST(MetricsEval, MeanOverReportsAveragesMetricsSkipsNullsAndSumsCounts) {
  const Prediction& gt = ground_truth();
  Prediction scaled = as_prediction(gt);
  for (auto& f : scaled.frames)
    for (float& v : f.local_points) v *= 1.2f;
  nlohmann::json a = report_json(evaluate(as_prediction(gt), gt, "a.npz", "gt.npz"));
  nlohmann::json b = report_json(evaluate(scaled, gt, "b.npz", "gt.npz"));
  b["columns"]["all"]["motion"]["iou"] = nullptr;  // as when a clip has nothing to score
  const nlohmann::json m = mean_report_json({a, b});
  EXPECT_NEAR(m["columns"]["all"]["depth"]["none"]["abs_rel"].get<double>(), 0.1, 1e-5);  // (0 + 0.2) / 2
  EXPECT_EQ(m["columns"]["all"]["motion"]["iou"].get<double>(), 1.0);                    // only a has it
  EXPECT_EQ(m["columns"]["all"]["frames"].get<double>(), 24);                            // 12 + 12
  EXPECT_EQ(m["frames"].get<double>(), 24);
  EXPECT_EQ(m["reports"], 2);
  EXPECT_EQ(m["prediction"], "a.npz");
  EXPECT_NE(report_table(m).find("motion IoU"), std::string::npos);
}

TEST(MetricsEval, StaticBaselineCopiesTheLastObservedFrame) {
  const Prediction& gt = ground_truth();
  const EvalReport r = evaluate(as_prediction(gt), gt, "pred.npz", "gt.npz");
  // Hand count of label agreement between frame 2 and frames 3-5, and frame 8 and 9-11.
  int64_t same = 0, total = 0;
  for (int w = 0; w < 2; ++w)
    for (int k = 3; k < 6; ++k) {
      const PredictedFrame& last = gt.frames[w * 6 + 2];
      const PredictedFrame& f = gt.frames[w * 6 + k];
      for (size_t px = 0; px < f.confidence.size(); ++px) same += last.label(px) == f.label(px), ++total;
    }
  EXPECT_EQ(r.baseline.frames, 6);
  EXPECT_NEAR(r.baseline.segmentation.pa, double(same) / total, 1e-12);
  EXPECT_LT(r.baseline.segmentation.pa, 1.0);
  EXPECT_GT(r.baseline.trajectory.ate, 0.1);  // the ego moves, the baseline camera does not
  EXPECT_GT(r.baseline.depth[kNone].abs_rel, 0.0);
}

TEST(MetricsEval, MissingHeadsAreSkippedAndSaid) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  for (auto& f : p.frames) {
    f.semantics.clear();
    f.motion.clear();
  }
  const EvalReport r = evaluate(p, gt, "pred.npz", "gt.npz");
  EXPECT_FALSE(r.all.segmentation.valid);
  EXPECT_FALSE(r.all.motion.valid);
  EXPECT_TRUE(r.baseline.segmentation.valid);  // the baseline is ground truth: it has labels
  ASSERT_EQ(r.notes.size(), 2u);
  const auto j = report_json(r);
  EXPECT_TRUE(j["columns"]["all"]["segmentation"]["miou"].is_null());
  EXPECT_TRUE(j["columns"]["all"]["depth"]["median_scale"]["abs_rel"].is_number());
}

TEST(MetricsEval, MismatchedSizeAndUnknownFrameAreErrorsNamingTheFile) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  p.width = 70;
  try {
    evaluate(p, gt, "pred.npz", "gt.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pred.npz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("70x56"), std::string::npos);
  }
  Prediction q = as_prediction(gt);
  q.frames[1].frame_index = 99;  // an observed frame the ground truth does not have
  try {
    evaluate(q, gt, "pred.npz", "gt.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame_index 99"), std::string::npos);
  }
}

TEST(MetricsEval, FutureFramesPastTheClipEndAreSkippedAndSaid) {
  const Prediction& gt = ground_truth();
  Prediction p = as_prediction(gt);
  p.frames[5].frame_index = 99;  // the last window predicts beyond the clip
  const EvalReport r = evaluate(p, gt, "pred.npz", "gt.npz");
  EXPECT_EQ(r.frames, static_cast<int>(p.frames.size()) - 1);
  bool said = false;
  for (const auto& note : r.notes) said |= note.find("1 future frame(s) predict past") != std::string::npos;
  EXPECT_TRUE(said);
}
