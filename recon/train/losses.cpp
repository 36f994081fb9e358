#include "recon/train/losses.h"

#include <torch/torch.h>

#include "recon/semantics.h"
#include "recon/train/photometric_loss.h"
#include "recon/train/pinhole_loss.h"
#include "recon/train/road_geometry_loss.h"

namespace lfg::train {
namespace F = torch::nn::functional;
using torch::indexing::Slice;

namespace {

// Sum over the pixel axes (H, W) of a [B,F,H,W] tensor.
torch::Tensor sum_pixels(const torch::Tensor& x) { return x.sum({2, 3}); }

// Valid-pixel mean per frame: [B,F].
torch::Tensor masked_frame_mean(const torch::Tensor& value, const torch::Tensor& valid) {
  return sum_pixels(value * valid) / sum_pixels(valid).clamp_min(1.0);
}

// Current + omega * future over the frame axis of a [B,F] loss.
torch::Tensor combine_frames(const torch::Tensor& per_frame, int observed, double future_weight) {
  torch::Tensor current = per_frame.index({Slice(), Slice(0, observed)}).mean();
  if (per_frame.size(1) <= observed) return current;
  return current + future_weight * per_frame.index({Slice(), Slice(observed)}).mean();
}

// combine_frames over the frames flagged in `has` [B,F] only (frames without labels count nothing).
torch::Tensor combine_flagged_frames(const torch::Tensor& per_frame, const torch::Tensor& has, int observed,
                                     double future_weight) {
  auto part = [&](const Slice& frames) {
    const torch::Tensor h = has.index({Slice(), frames});
    return (per_frame.index({Slice(), frames}) * h).sum() / h.sum().clamp_min(1.0);
  };
  torch::Tensor current = part(Slice(0, observed));
  if (per_frame.size(1) <= observed) return current;
  return current + future_weight * part(Slice(observed));
}

torch::Tensor zero_like_loss(const torch::Tensor& reference) { return torch::zeros({}, reference.options()); }

// Each pixel's class where the targets state one (the teacher's class over 0.5, or a partial label that
// allows a single class), -1 elsewhere: [B,F,H,W]. Undefined where the targets have no classes.
torch::Tensor known_classes(const TeacherTargets& t) {
  if (t.semantics.defined()) {
    const auto [p, c] = t.semantics.max(-1);
    return torch::where(p > 0.5, c, torch::full_like(c, -1));
  }
  if (!t.allowed.defined()) return {};
  const torch::Tensor c = t.allowed.argmax(-1);
  return torch::where(t.allowed.sum(-1) == 1, c, torch::full_like(c, -1));
}

// Relative transforms of all pairs i < j of [B,F,4,4] camera-to-world poses: R_i^T R_j and
// R_i^T (t_j - t_i), each [B,P,3,3] and [B,P,3].
struct RelativePoses {
  torch::Tensor rotation, translation;
};
RelativePoses relative_poses(const torch::Tensor& poses, const torch::Tensor& translation_scale,
                             const std::vector<int64_t>& first, const std::vector<int64_t>& second) {
  const auto opts = torch::TensorOptions().dtype(torch::kLong).device(poses.device());
  const torch::Tensor i = torch::tensor(first, opts), j = torch::tensor(second, opts);
  const torch::Tensor R = poses.index({Slice(), Slice(), Slice(0, 3), Slice(0, 3)});
  const torch::Tensor t = poses.index({Slice(), Slice(), Slice(0, 3), 3}) * translation_scale.view({-1, 1, 1});
  const torch::Tensor Ri_T = R.index_select(1, i).transpose(-1, -2);
  RelativePoses rel;
  rel.rotation = torch::matmul(Ri_T, R.index_select(1, j));
  rel.translation = torch::matmul(Ri_T, (t.index_select(1, j) - t.index_select(1, i)).unsqueeze(-1)).squeeze(-1);
  return rel;
}

// Geodesic angle between rotations, via atan2(|sin|, cos): finite gradients at zero angle, where acos
// has none. Computed in double so identical rotations give (almost exactly) zero.
torch::Tensor geodesic_angle(const torch::Tensor& Ra, const torch::Tensor& Rb) {
  const torch::Tensor D = torch::matmul(Ra.transpose(-1, -2), Rb).to(torch::kDouble);
  const torch::Tensor cos = (D.diagonal(0, -2, -1).sum(-1) - 1.0) * 0.5;
  const torch::Tensor w = torch::stack({D.select(-2, 2).select(-1, 1) - D.select(-2, 1).select(-1, 2),
                                        D.select(-2, 0).select(-1, 2) - D.select(-2, 2).select(-1, 0),
                                        D.select(-2, 1).select(-1, 0) - D.select(-2, 0).select(-1, 1)},
                                       -1);
  const torch::Tensor sin = 0.5 * torch::sqrt(w.pow(2).sum(-1) + 1e-30);
  return torch::atan2(sin, cos).to(Ra.scalar_type());
}

torch::Tensor huber(const torch::Tensor& x, double delta) {
  const torch::Tensor a = x.abs();
  return torch::where(a < delta, 0.5 * a.pow(2), delta * (a - 0.5 * delta));
}

}  // namespace

const std::vector<std::string>& LossTerms::names() {
  static const std::vector<std::string> n{"points", "confidence", "pose", "segmentation", "motion", "photometric", "rays", "road"};
  return n;
}

std::vector<double> LossTerms::values() const {
  std::vector<double> v;
  for (const torch::Tensor* t : {&points, &confidence, &pose, &segmentation, &motion, &photometric, &rays, &road})
    v.push_back(t->defined() ? t->item<double>() : 0.0);
  return v;
}

ScaleAlignment align_scales(const torch::Tensor& student_points, const TeacherTargets& targets) {
  const torch::Tensor& g = targets.local_points;
  const torch::Tensor& v = targets.valid;
  ScaleAlignment a;
  const torch::Tensor count = v.sum({1, 2, 3}).clamp_min(1.0);
  a.target_scale = ((g.norm(2, -1) * v).sum({1, 2, 3}) / count).clamp_min(1e-6).detach();
  const torch::Tensor gn = g / a.target_scale.view({-1, 1, 1, 1, 1});
  const torch::Tensor w = v / gn.select(-1, 2).clamp_min(1e-6).pow(2);
  const torch::Tensor num = (w * (student_points * gn).sum(-1)).sum({1, 2, 3});
  const torch::Tensor den = (w * student_points.pow(2).sum(-1)).sum({1, 2, 3}).clamp_min(1e-12);
  a.student_scale = num / den;
  return a;
}

namespace {
// Normalised target points [B,F,H,W,3], aligned student points, and target depth.
struct AlignedPoints {
  torch::Tensor student, target, depth;
};
AlignedPoints aligned_points(const StudentOutputs& student, const TeacherTargets& targets,
                             const ScaleAlignment& align) {
  AlignedPoints p;
  p.target = targets.local_points / align.target_scale.view({-1, 1, 1, 1, 1});
  p.student = student.local_points * align.student_scale.view({-1, 1, 1, 1, 1});
  p.depth = p.target.select(-1, 2).clamp_min(1e-6);
  return p;
}
}  // namespace

torch::Tensor point_loss(const StudentOutputs& student, const TeacherTargets& targets, const ScaleAlignment& align) {
  const AlignedPoints p = aligned_points(student, targets, align);
  const torch::Tensor err = (p.student - p.target).abs().mean(-1) / p.depth;
  return masked_frame_mean(err, targets.valid);
}

torch::Tensor confidence_loss(const StudentOutputs& student, const TeacherTargets& targets,
                              const ScaleAlignment& align, double threshold) {
  const AlignedPoints p = aligned_points(student, targets, align);
  const torch::Tensor err = ((p.student - p.target).norm(2, -1) / p.depth).detach();
  const torch::Tensor target = targets.valid * (err < threshold).to(err.scalar_type());
  return F::binary_cross_entropy_with_logits(student.conf, target,
                                             F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone))
      .mean({2, 3});
}

torch::Tensor segmentation_loss(const torch::Tensor& logits, const torch::Tensor& target,
                                const std::array<double, 7>& class_weights) {
  const torch::Tensor w_class = torch::tensor(std::vector<double>(class_weights.begin(), class_weights.end()),
                                              logits.options());
  const torch::Tensor w_pixel = (target * w_class).sum(-1);
  const torch::Tensor bce = F::binary_cross_entropy_with_logits(
                                logits, target, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone))
                                .sum(-1);
  return (bce * w_pixel).mean({2, 3});
}

torch::Tensor partial_label_loss(const torch::Tensor& logits, const torch::Tensor& allowed,
                                 const std::array<double, 7>& class_weights, torch::Tensor* labelled_frames) {
  const torch::Tensor w_class = torch::tensor(std::vector<double>(class_weights.begin(), class_weights.end()),
                                              logits.options());
  const torch::Tensor count = allowed.sum(-1);
  const torch::Tensor labelled = (count > 0).to(logits.scalar_type());
  const torch::Tensor w_pixel = (allowed * w_class).sum(-1) / count.clamp_min(1.0);
  // A large finite penalty rather than -inf keeps the log-sum-exp (and its gradient) finite on
  // pixels that allow nothing; they are multiplied by 0 below.
  const torch::Tensor log_p = torch::log_softmax(logits, -1) + (allowed - 1.0) * 1e4;
  const torch::Tensor nll = -torch::logsumexp(log_p, -1) * labelled * w_pixel;
  if (labelled_frames) *labelled_frames = (labelled.sum({2, 3}) > 0).to(logits.scalar_type());
  return nll.sum({2, 3}) / labelled.sum({2, 3}).clamp_min(1.0);
}

torch::Tensor motion_loss(const torch::Tensor& logits, const torch::Tensor& target, double pos_weight) {
  auto options = F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone);
  if (pos_weight != 1.0) options.pos_weight(torch::full({1}, pos_weight, logits.options()));
  return F::binary_cross_entropy_with_logits(logits, target, options).mean({2, 3});
}

torch::Tensor static_motion_loss(const torch::Tensor& logits, const torch::Tensor& allowed, torch::Tensor* labelled_frames) {
  std::vector<double> movable(kNumClasses, 0.0);
  for (int c = 0; c < kNumClasses; ++c) movable[c] = can_move(static_cast<SemanticClass>(c)) ? 1.0 : 0.0;
  const torch::Tensor may_move = (allowed * torch::tensor(movable, allowed.options())).sum(-1) > 0;
  const torch::Tensor still = ((allowed.sum(-1) > 0) & ~may_move).to(logits.scalar_type());
  if (labelled_frames) *labelled_frames = (still.sum({2, 3}) > 0).to(logits.scalar_type());
  const torch::Tensor bce = F::binary_cross_entropy_with_logits(
      logits, torch::zeros_like(logits), F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
  return (bce * still).sum({2, 3}) / still.sum({2, 3}).clamp_min(1.0);
}

torch::Tensor pose_pair_loss(const StudentOutputs& student, const TeacherTargets& targets,
                             const ScaleAlignment& align, const LossWeights& weights, int observed,
                             std::vector<bool>* pair_is_future) {
  const int64_t frames = student.poses.size(1);
  std::vector<int64_t> first, second;
  if (pair_is_future) pair_is_future->clear();
  for (int64_t i = 0; i < frames; ++i)
    for (int64_t j = i + 1; j < frames; ++j) {
      first.push_back(i);
      second.push_back(j);
      if (pair_is_future) pair_is_future->push_back(j >= observed);
    }
  if (first.empty()) return torch::zeros({student.poses.size(0), 0}, student.poses.options());
  const RelativePoses s = relative_poses(student.poses, align.student_scale, first, second);
  const RelativePoses t = relative_poses(targets.poses, 1.0 / align.target_scale, first, second);
  const torch::Tensor rotation = geodesic_angle(s.rotation, t.rotation);
  const torch::Tensor translation = huber(s.translation - t.translation, weights.huber_delta).sum(-1);
  return rotation + weights.translation * translation;
}

LossTerms lfg_loss(const StudentOutputs& student, const TeacherTargets& targets, const LossWeights& weights,
                   const ActiveLosses& active, int observed) {
  const torch::Tensor zero = zero_like_loss(student.local_points);
  LossTerms terms;
  terms.points = terms.confidence = terms.pose = zero;
  if (targets.local_points.defined()) {  // geometry and pose teachers (not on real video)
    const ScaleAlignment align = align_scales(student.local_points, targets);
    if (active.points)
      terms.points = weights.points * combine_frames(point_loss(student, targets, align), observed, weights.future);
    if (active.confidence)
      terms.confidence = weights.confidence * combine_frames(confidence_loss(student, targets, align,
                                                                             weights.conf_threshold),
                                                             observed, weights.future);
    if (active.pose) {
      std::vector<bool> future;
      const torch::Tensor pairs = pose_pair_loss(student, targets, align, weights, observed, &future);
      std::vector<int64_t> current_idx, future_idx;
      for (size_t p = 0; p < future.size(); ++p) (future[p] ? future_idx : current_idx).push_back(int64_t(p));
      const auto opts = torch::TensorOptions().dtype(torch::kLong).device(pairs.device());
      torch::Tensor pose = zero;
      if (!current_idx.empty()) pose = pose + pairs.index_select(1, torch::tensor(current_idx, opts)).mean();
      if (!future_idx.empty())
        pose = pose + weights.future * pairs.index_select(1, torch::tensor(future_idx, opts)).mean();
      terms.pose = weights.pose * pose;
    }
  }
  terms.segmentation = zero;
  if (active.segmentation && student.segmentation.defined()) {
    if (targets.semantics.defined()) {
      terms.segmentation = weights.segmentation * combine_frames(segmentation_loss(student.segmentation, targets.semantics,
                                                                                   weights.class_weights),
                                                                 observed, weights.future);
    } else if (targets.allowed.defined()) {
      torch::Tensor labelled;
      const torch::Tensor per_frame =
          partial_label_loss(student.segmentation, targets.allowed, weights.class_weights, &labelled);
      terms.segmentation = weights.segmentation * combine_flagged_frames(per_frame, labelled, observed, weights.future);
    }
  }
  terms.motion = zero;
  if (active.motion && student.motion.defined()) {
    if (targets.motion.defined()) {
      terms.motion = weights.motion * combine_frames(motion_loss(student.motion, targets.motion, weights.motion_pos_weight),
                                                     observed, weights.future);
    } else if (targets.allowed.defined()) {
      torch::Tensor labelled;
      const torch::Tensor per_frame = static_motion_loss(student.motion, targets.allowed, &labelled);
      terms.motion = weights.motion * combine_flagged_frames(per_frame, labelled, observed, weights.future);
    }
  }
  terms.photometric = zero;
  if (active.photometric && targets.frames.defined())
    terms.photometric =
        weights.photometric * combine_frames(photometric_loss(student.local_points, student.poses, targets.frames,
                                                              {weights.ssim, weights.smoothness, weights.geometry, weights.warp},
                                                              targets.focal),
                                             observed, weights.photometric_future);
  terms.rays = zero;
  if (active.rays && !targets.local_points.defined())
    terms.rays =
        weights.rays * combine_frames(pinhole_loss(student.local_points, targets.focal), observed, weights.future);
  terms.road = zero;
  if (weights.road_geometry > 0 && !targets.local_points.defined()) {
    const torch::Tensor classes = known_classes(targets);
    if (classes.defined()) {
      torch::Tensor has;
      const torch::Tensor per_frame = road_geometry_loss(student.local_points, classes, weights.road_weighting, &has);
      // A predicted frame's road is as much a plane as an observed one's: omega 1.
      terms.road = weights.road_geometry * combine_flagged_frames(per_frame, has, observed, 1.0);
    }
  }
  terms.total = terms.points + terms.confidence + terms.pose + terms.segmentation + terms.motion + terms.photometric +
                terms.rays + terms.road;
  return terms;
}

}  // namespace lfg::train
