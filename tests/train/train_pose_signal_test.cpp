// Why the bundled model learned no ego-motion, measured on the clips the trainer draws (synthetic
// street, 6 frames at 2, 5 and 10 Hz, 224x126): what the pose term charges a student that predicts no
// motion at all, against what the point term charges a student whose depth is 5 % off. An objective in
// which standing still is cheap gives the camera head almost no gradient.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdio>

#include "recon/train/losses.h"
#include "recon/train/samples.h"

namespace lfg::train {
namespace {

using torch::indexing::Slice;

struct Probe {
  double zero_motion_pose = 0, depth_error_points = 0, mean_step = 0, grad_zero_motion = 0;
};

Probe probe(const LossWeights& w) {
  Probe p;
  const int clips = 6;
  for (int i = 0; i < clips; ++i) {
    const double hz = (i % 3 == 0) ? 2 : (i % 3 == 1) ? 5 : 10;
    const std::vector<PredictedFrame> frames = render_training_frames(500 + i, hz, 4, 6, 224, 126, 2);
    TeacherTargets t;
    std::vector<torch::Tensor> pts, valid, poses;
    for (const auto& fr : frames) {
      pts.push_back(torch::from_blob(const_cast<float*>(fr.local_points.data()), {126, 224, 3}).clone());
      valid.push_back((torch::from_blob(const_cast<float*>(fr.confidence.data()), {126, 224}) > 0.5).to(torch::kFloat));
      torch::Tensor T = torch::empty({4, 4});
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) T[r][c] = fr.cam_to_world(r, c);
      poses.push_back(T);
    }
    t.local_points = torch::stack(pts).unsqueeze(0);
    t.valid = torch::stack(valid).unsqueeze(0);
    t.poses = torch::stack(poses).unsqueeze(0);
    StudentOutputs still;
    still.local_points = t.local_points.clone();
    still.conf = torch::zeros_like(t.valid);
    // No ego-motion: every camera at the first one's pose; the translations are what the head learns.
    still.poses = t.poses.index({Slice(), Slice(0, 1)}).expand_as(t.poses).clone().requires_grad_(true);
    ActiveLosses pose_only{false, false, true, false, false}, points_only{true, false, false, false, false};
    const torch::Tensor zero_motion = lfg_loss(still, t, w, pose_only, 3).pose;
    zero_motion.backward();
    p.grad_zero_motion += still.poses.grad().index({Slice(), Slice(), Slice(0, 3), 3}).norm().item<double>() / clips;
    p.zero_motion_pose += zero_motion.item<double>() / clips;
    StudentOutputs off = still;
    off.poses = t.poses.clone();
    // 5 % depth error that grows across the image (a scale cannot absorb it).
    const torch::Tensor ramp = torch::linspace(0.95, 1.05, 224).view({1, 1, 1, 224, 1});
    off.local_points = t.local_points * ramp;
    p.depth_error_points += lfg_loss(off, t, w, points_only, 3).points.item<double>() / clips;
    const ScaleAlignment a = align_scales(t.local_points, t);
    const torch::Tensor c = t.poses.index({0, Slice(), Slice(0, 3), 3});
    p.mean_step += ((c.index({Slice(1)}) - c.index({Slice(0, -1)})).norm(2, -1).mean() / a.target_scale[0]).item<double>() / clips;
  }
  return p;
}

TEST(TrainPoseSignal, StandingStillCostsAsMuchAsAFivePercentDepthError) {
  LossWeights paper;  // the paper's weights as the bundled model trained with them until now
  paper.pose = 0.1;
  paper.translation = 1.0;
  paper.huber_delta = 0.1;
  const Probe before = probe(paper);
  const Probe after = probe(LossWeights{});
  std::printf("[ pose signal ] mean normalised step between frames %.4f (Huber delta was %.2f)\n", before.mean_step,
              paper.huber_delta);
  std::printf("[ pose signal ] paper weights: zero-motion pose loss %.5f, 5%% depth error point loss %.5f, ratio %.3f, "
              "|d loss / d t| %.4f\n", before.zero_motion_pose, before.depth_error_points,
              before.zero_motion_pose / before.depth_error_points, before.grad_zero_motion);
  std::printf("[ pose signal ] defaults now: zero-motion pose loss %.5f, 5%% depth error point loss %.5f, ratio %.3f, "
              "|d loss / d t| %.4f\n", after.zero_motion_pose, after.depth_error_points,
              after.zero_motion_pose / after.depth_error_points, after.grad_zero_motion);
  EXPECT_GT(after.zero_motion_pose, after.depth_error_points);
}

}  // namespace
}  // namespace lfg::train
