#pragma once
// INTERNAL (includes torch): self-supervised depth and ego-motion from unlabelled video, the recipe
// of Monodepth2 (Godard et al., ICCV 2019) written for LFG's outputs. Each frame t is rebuilt from
// its neighbours s = t - 1 and t + 1 of the same clip: the student's point map of t, moved by the
// student's relative pose T_s^-1 T_t, projected into s and sampled there (bilinear, border
// padding). The error is 0.85 (1 - SSIM) / 2 + 0.15 L1 (3x3 SSIM), the per-pixel minimum over
// sources (occlusions show in one neighbour, not both), and auto-masked: the minimum also runs
// over the un-warped neighbours, so a pixel that does not change between frames (a car at the
// ego's speed, a static camera, the bonnet) teaches nothing. Plus edge-aware smoothness of the
// mean-normalised inverse depth.
//
// And the geometry-consistency term of SC-SfMLearner (Bian et al., NeurIPS 2019): the depth of each
// target point seen from the source camera must match the source's own depth map there, |z_t->s -
// z_s| / (z_t->s + z_s). Without it, nothing ties the depth scale of one frame to its neighbours':
// the per-pixel minimum lets each frame agree with one neighbour only, so a window's depths could
// drift in scale from its first frame to its last, and the whole-clip chaining, which matches the
// depth of the frame two windows share, compounds that drift window after window.
//
// The projection uses the clip's focal length where the clip states it (a KITTI calib.txt: the
// crop keeps its principal point at the centre, window_view.h), else the one the student's own
// point map implies (the least-squares f of u - cx = f x / z, principal point at the image centre),
// so no intrinsics are needed and the loss is consistent with how the network describes its
// cameras. The implied focal alone let the street student settle on 282 px for kitti-seq1's
// 489 px camera (lfg-street-3), and every warp through it is wrong. Future frames are rebuilt the
// same way from the real future frames of the clip: it trains the predicted depth and motion too.
#include <torch/types.h>

namespace lfg::train {

// How a target pixel u finds its place in the source. kProjected: pi(R p + t), the source camera's
// projection of the pixel's point p. kResidual: u + pi(R p + t) - pi(p), the pixel moved by the motion
// its point makes. The two agree where the point map is a centred pinhole; where it is not, kProjected
// shifts the image even for a camera that stands still (the street students' maps were 4-5 px off a
// pinhole on kitti-seq1, docs/street-student.md), and kResidual is the identity there, so the loss
// sees only what the depth and the motion explain. The rays term keeps the map a pinhole.
enum class Warp { kProjected, kResidual };

struct PhotometricWeights {
  double ssim = 0.85;         // alpha of the SSIM term (1 - alpha on L1)
  double smoothness = 1e-3;   // edge-aware smoothness weight
  double geometry = 0.0;      // depth consistency between neighbours (0: off, SC-SfMLearner uses 0.5)
  Warp warp = Warp::kProjected;
};

// local_points [B,F,H,W,3] camera-frame points, poses [B,F,4,4] camera-to-world, frames [B,F,3,H,W]
// RGB in [0,1], known_focal [B] the clip's focal length in pixels of these frames (0 where unknown;
// an undefined tensor: unknown everywhere). Returns the per-frame loss [B,F] (reprojection +
// smoothness + geometry consistency).
torch::Tensor photometric_loss(const torch::Tensor& local_points, const torch::Tensor& poses,
                               const torch::Tensor& frames, const PhotometricWeights& weights,
                               const torch::Tensor& known_focal = {});

// The parts, for tests: the per-pixel error [B,H,W] between images [B,3,H,W], and the image of
// `source` [B,3,H,W] seen from the target camera (points [B,H,W,3] in the target's frame, relative
// transform target -> source [B,4,4], source focal [B]), warped as `warp` says.
torch::Tensor photometric_error(const torch::Tensor& a, const torch::Tensor& b, double ssim_weight);
torch::Tensor warp_source(const torch::Tensor& source, const torch::Tensor& target_points,
                          const torch::Tensor& target_to_source, const torch::Tensor& source_focal,
                          Warp warp = Warp::kProjected);
// Mean normalised depth disagreement [B] between the target's points [B,H,W,3] moved into the source
// frame and the source's point map [B,H,W,3] sampled where they project (pixels projecting outside
// the source are left out).
torch::Tensor depth_inconsistency(const torch::Tensor& source_points, const torch::Tensor& target_points,
                                  const torch::Tensor& target_to_source, const torch::Tensor& source_focal,
                                  Warp warp = Warp::kProjected);
// Focal length in pixels implied by point maps [B,H,W,3] (principal point at the image centre): [B].
torch::Tensor implied_focal(const torch::Tensor& points);
// known_focal [B] where it is > 0, else `fallback` [B]; `fallback` alone when known_focal is undefined.
torch::Tensor known_or(const torch::Tensor& known_focal, const torch::Tensor& fallback);

}  // namespace lfg::train
