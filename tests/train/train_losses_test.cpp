// The distillation losses on hand-made cases with known answers.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "recon/train/losses.h"

namespace lfg::train {
namespace {

using torch::indexing::Slice;

torch::Tensor rotation(double ax, double ay, double az) {
  auto c = [](double a) { return std::cos(a); };
  auto s = [](double a) { return std::sin(a); };
  torch::Tensor Rx = torch::tensor({1.0, 0.0, 0.0, 0.0, c(ax), -s(ax), 0.0, s(ax), c(ax)}).view({3, 3});
  torch::Tensor Ry = torch::tensor({c(ay), 0.0, s(ay), 0.0, 1.0, 0.0, -s(ay), 0.0, c(ay)}).view({3, 3});
  torch::Tensor Rz = torch::tensor({c(az), -s(az), 0.0, s(az), c(az), 0.0, 0.0, 0.0, 1.0}).view({3, 3});
  return torch::matmul(Rz, torch::matmul(Ry, Rx)).to(torch::kFloat);
}

torch::Tensor pose(double ax, double ay, double az, double tx, double ty, double tz) {
  torch::Tensor T = torch::eye(4);
  T.index_put_({Slice(0, 3), Slice(0, 3)}, rotation(ax, ay, az));
  T.index_put_({Slice(0, 3), 3}, torch::tensor({float(tx), float(ty), float(tz)}));
  return T;
}

// One clip of 4 frames (2 observed, 2 future), 3x5 pixels, points in front of the camera.
constexpr int kFrames = 4, kObserved = 2, kH = 3, kW = 5;

TeacherTargets make_targets() {
  torch::manual_seed(7);
  TeacherTargets t;
  torch::Tensor xy = torch::rand({1, kFrames, kH, kW, 2}) * 4 - 2;
  torch::Tensor z = torch::rand({1, kFrames, kH, kW, 1}) * 20 + 2;
  t.local_points = torch::cat({xy * z, z}, -1);
  t.valid = torch::ones({1, kFrames, kH, kW});
  t.valid.index_put_({0, Slice(), 0, 0}, 0.0);  // a "sky" pixel in every frame
  t.poses = torch::stack({pose(0, 0, 0, 0, 0, 0), pose(0.01, 0.05, 0, 0.1, 0, 1.5), pose(0.02, 0.1, 0.01, 0.3, 0, 3),
                          pose(0.03, 0.2, 0.0, 0.6, 0.05, 4.4)})
                .unsqueeze(0);
  return t;
}

StudentOutputs student_from(const TeacherTargets& t) {
  StudentOutputs s;
  s.local_points = t.local_points.clone();
  s.conf = torch::zeros({1, kFrames, kH, kW});
  s.poses = t.poses.clone();
  return s;
}

// Applies camera-to-world G * T to every pose of a [1,F,4,4] tensor.
torch::Tensor transform_all(const torch::Tensor& poses, const torch::Tensor& G) { return torch::matmul(G, poses); }

double pose_loss_value(const StudentOutputs& s, const TeacherTargets& t) {
  ActiveLosses only_pose{false, false, true, false, false};
  return lfg_loss(s, t, LossWeights{}, only_pose, kObserved).pose.item<double>();
}

TEST(TrainLosses, PoseLossIsZeroForIdenticalRelativePoses) {
  TeacherTargets t = make_targets();
  StudentOutputs s = student_from(t);
  // The student's world frame differs from the teacher's by a rigid motion and a scale (its points
  // and translations are in other units): the relative poses agree, so the loss is zero.
  torch::Tensor G = pose(0.4, -1.1, 0.3, 5, -2, 7);
  s.poses = transform_all(t.poses, G);
  s.poses.index({Slice(), Slice(), Slice(0, 3), 3}).mul_(2.5);
  s.local_points = s.local_points * 2.5;
  EXPECT_NEAR(pose_loss_value(s, t), 0.0, 1e-5);
}

TEST(TrainLosses, PoseLossIsUnchangedByAGlobalRigidTransform) {
  TeacherTargets t = make_targets();
  StudentOutputs s = student_from(t);
  s.poses = torch::stack({pose(0, 0, 0, 0, 0, 0), pose(0.1, 0.0, 0, 0.0, 0, 1.0), pose(0.0, 0.3, 0.01, 0.5, 0, 2),
                          pose(0.2, 0.1, 0.0, 0.1, 0.5, 5.0)})
                .unsqueeze(0);
  const double before = pose_loss_value(s, t);
  ASSERT_GT(before, 0.05);  // the poses really differ
  TeacherTargets moved = t;
  moved.poses = transform_all(t.poses, pose(-0.7, 0.9, 2.0, -30, 4, 12));
  StudentOutputs s_moved = s;
  s_moved.poses = transform_all(s.poses, pose(1.2, 0.2, -0.5, 3, 3, -9));
  EXPECT_NEAR(pose_loss_value(s, moved), before, 1e-4 * before);
  EXPECT_NEAR(pose_loss_value(s_moved, t), before, 1e-4 * before);
}

TEST(TrainLosses, PoseLossMeasuresTheGeodesicAngleOfOnePair) {
  // Two observed frames, no future: the loss is weight_pose * (angle + Huber(translation)).
  TeacherTargets t;
  t.local_points = torch::ones({1, 2, 1, 1, 3});
  t.valid = torch::ones({1, 2, 1, 1});
  t.poses = torch::stack({pose(0, 0, 0, 0, 0, 0), pose(0, 0, 0, 0, 0, 0)}).unsqueeze(0);
  StudentOutputs s;
  s.local_points = t.local_points.clone();
  s.conf = torch::zeros({1, 2, 1, 1});
  s.poses = torch::stack({pose(0, 0, 0, 0, 0, 0), pose(0, 0.3, 0, 0, 0, 0)}).unsqueeze(0);
  LossWeights w;
  ActiveLosses only_pose{false, false, true, false, false};
  EXPECT_NEAR(lfg_loss(s, t, w, only_pose, 2).pose.item<double>(), w.pose * 0.3, 1e-5);
}

TEST(TrainLosses, PointLossIsUnchangedByAGlobalScale) {
  TeacherTargets t = make_targets();
  StudentOutputs s = student_from(t);
  s.local_points = s.local_points + torch::randn_like(s.local_points) * 0.5;  // an imperfect student
  ActiveLosses geometry{true, true, false, false, false};
  const LossTerms base = lfg_loss(s, t, LossWeights{}, geometry, kObserved);
  ASSERT_GT(base.points.item<double>(), 1e-3);
  StudentOutputs s_scaled = s;
  s_scaled.local_points = s.local_points * 3.7;
  TeacherTargets t_scaled = t;
  t_scaled.local_points = t.local_points * 0.2;
  for (const auto& [student, targets] : {std::pair{s_scaled, t}, std::pair{s, t_scaled}, std::pair{s_scaled, t_scaled}}) {
    const LossTerms scaled = lfg_loss(student, targets, LossWeights{}, geometry, kObserved);
    EXPECT_NEAR(scaled.points.item<double>(), base.points.item<double>(), 1e-5 * base.points.item<double>());
    EXPECT_NEAR(scaled.confidence.item<double>(), base.confidence.item<double>(), 1e-6);
  }
}

TEST(TrainLosses, PointLossIsZeroForAScaledCopyAndIgnoresSky) {
  TeacherTargets t = make_targets();
  StudentOutputs s = student_from(t);
  s.local_points = s.local_points * 0.01;
  s.local_points.index_put_({0, Slice(), 0, 0}, torch::tensor({100.f, -50.f, 3.f}));  // sky pixels are ignored
  ActiveLosses geometry{true, false, false, false, false};
  EXPECT_NEAR(lfg_loss(s, t, LossWeights{}, geometry, kObserved).points.item<double>(), 0.0, 1e-6);
}

TEST(TrainLosses, FutureFramesWeighTenTimes) {
  TeacherTargets t = make_targets();
  t.valid = torch::ones_like(t.valid);
  StudentOutputs s = student_from(t);
  // Perturb one future frame (the optimal scale spreads some error to the others).
  ActiveLosses geometry{true, false, false, false, false};
  StudentOutputs s_future = s;
  s_future.local_points = s.local_points.clone();
  s_future.local_points.index({0, 3}).mul_(torch::tensor({1.0f, 1.0f, 1.1f}));
  const ScaleAlignment align = align_scales(s_future.local_points, t);
  const torch::Tensor per_frame = point_loss(s_future, t, align);
  const double future_mean = per_frame.index({Slice(), Slice(kObserved)}).mean().item<double>();
  const double current_mean = per_frame.index({Slice(), Slice(0, kObserved)}).mean().item<double>();
  const double total = lfg_loss(s_future, t, LossWeights{}, geometry, kObserved).points.item<double>();
  EXPECT_NEAR(total, current_mean + 10.0 * future_mean, 1e-6);
  EXPECT_GT(future_mean, 1e-3);  // so weight 1 and weight 10 give different totals
}

TEST(TrainLosses, ClassWeightsAreAppliedAsStated) {
  // Zero logits: every class's BCE term is ln 2, so a pixel of class c costs w_c * 7 ln 2.
  const std::array<double, 7> weights = LossWeights{}.class_weights;
  const std::array<double, 7> paper{0.5, 1.2, 1.6, 1.8, 1.8, 0.3, 0.2};
  EXPECT_EQ(weights, paper);
  for (int c = 0; c < 7; ++c) {
    torch::Tensor target = torch::zeros({1, 1, 2, 2, 7});
    target.index_put_({Slice(), Slice(), Slice(), Slice(), c}, 1.0);
    const double loss = segmentation_loss(torch::zeros({1, 1, 2, 2, 7}), target, weights).item<double>();
    EXPECT_NEAR(loss, paper[c] * 7 * std::log(2.0), 1e-5) << "class " << c;
  }
  // Half road, half person: the mean of the two weights.
  torch::Tensor target = torch::zeros({1, 1, 1, 2, 7});
  target.index_put_({0, 0, 0, 0, 0}, 1.0);
  target.index_put_({0, 0, 0, 1, 2}, 1.0);
  EXPECT_NEAR(segmentation_loss(torch::zeros({1, 1, 1, 2, 7}), target, weights).item<double>(),
              (0.5 + 1.6) / 2 * 7 * std::log(2.0), 1e-5);
}

TEST(TrainLosses, ConfidenceTargetIsOneOnAccuratePointsAndZeroOnSky) {
  TeacherTargets t = make_targets();
  StudentOutputs s = student_from(t);
  // Exact points: target 1 everywhere except on the sky pixel; large logit where the target is 1.
  s.conf = torch::full({1, kFrames, kH, kW}, 20.0);
  s.conf.index_put_({0, Slice(), 0, 0}, -20.0);
  const ScaleAlignment align = align_scales(s.local_points, t);
  EXPECT_LT(confidence_loss(s, t, align, 0.05).max().item<double>(), 1e-6);
  s.conf.index_put_({0, Slice(), 0, 0}, 20.0);  // confident on the sky: BCE of 20 on 1 of 15 pixels
  EXPECT_NEAR(confidence_loss(s, t, align, 0.05).mean().item<double>(), 20.0 / 15, 1e-4);
}

TEST(TrainLosses, MotionLossIsBinaryCrossEntropy) {
  torch::Tensor logits = torch::tensor({2.0f, -1.0f}).view({1, 1, 1, 2});
  torch::Tensor target = torch::tensor({1.0f, 1.0f}).view({1, 1, 1, 2});
  const double expected = (std::log1p(std::exp(-2.0)) + std::log1p(std::exp(1.0))) / 2;
  EXPECT_NEAR(motion_loss(logits, target).item<double>(), expected, 1e-6);
  EXPECT_NEAR(motion_loss(logits, target, 3.0).item<double>(), 3 * expected, 1e-6);  // both pixels are positive
  EXPECT_NEAR(motion_loss(logits, torch::zeros_like(target), 3.0).item<double>(),
              motion_loss(logits, torch::zeros_like(target)).item<double>(), 1e-6);  // negatives keep weight 1
}

}  // namespace
}  // namespace lfg::train
