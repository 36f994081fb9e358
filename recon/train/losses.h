#pragma once
// The LFG distillation objective (paper Sec. 3.5 and supplement A) on LibTorch tensors. Internal to
// lfg_train: it includes torch headers, so only lfg_train's .cpp files and its tests include it.
//
// Layout: B clips of F = N observed + M future frames; frame f < N is observed. Every geometric
// quantity is normalised before it is compared (the paper normalises "all geometric outputs"):
//  - the target point maps and target camera translations are divided by the mean distance of the
//    valid target local points of each clip (pi3's normalisation);
//  - the prediction is aligned to the normalised target by the closed-form optimal scale s* of the
//    depth-weighted least-squares problem min_s sum |s p - g|^2 / z_g^2 over valid pixels, one s*
//    per clip for all its frames and its camera translations.
// So the point, confidence and pose losses do not change when either side is scaled globally.
#include <torch/types.h>

#include <array>
#include <string>
#include <vector>

#include "recon/train/photometric_loss.h"
#include "recon/train/road_geometry_loss.h"

namespace lfg::train {

// Student outputs, the raw values of the network heads.
struct StudentOutputs {
  torch::Tensor local_points;  // [B,F,H,W,3] camera-frame points (depth > 0)
  torch::Tensor conf;          // [B,F,H,W] confidence logits
  torch::Tensor poses;         // [B,F,4,4] camera-to-world
  torch::Tensor segmentation;  // [B,F,H,W,7] class logits; undefined when the model has no head
  torch::Tensor motion;        // [B,F,H,W] moving logits; undefined when the model has no head
};

// Teacher targets (the synthetic world's ground truth, or teacher files).
struct TeacherTargets {
  torch::Tensor local_points;  // [B,F,H,W,3]
  torch::Tensor valid;         // [B,F,H,W] float 1 where the teacher's geometry counts (0 on sky)
  torch::Tensor poses;         // [B,F,4,4] camera-to-world
  torch::Tensor semantics;     // [B,F,H,W,7] class probabilities; undefined: no segmentation loss
  torch::Tensor motion;        // [B,F,H,W] moving probability; undefined: no motion loss
  // Partial labels (CamVid): [B,F,H,W,7] 1 where the pixel's label allows the class, all 0 where the
  // pixel (or the whole frame) has no label. Used when `semantics` is undefined.
  torch::Tensor allowed;
  // Real video without teachers: [B,F,3,H,W] RGB in [0,1], the frames the photometric loss rebuilds.
  // With it, local_points, valid and poses are undefined (no geometry targets).
  torch::Tensor frames;
  // [B] the clip's focal length in pixels of the network's input, 0 where the clip does not state it;
  // undefined: no clip of the batch states it. The photometric and rays terms use it where known.
  torch::Tensor focal;
};

// Paper Sec. 4.1 and supplement A.
struct LossWeights {
  double points = 1.0;
  double confidence = 0.05;
  double pose = 1.0;
  double translation = 5.0;     // lambda_trans inside the pose loss
  double segmentation = 1.0;
  double motion = 1.0;
  double motion_pos_weight = 1.0;  // BCE weight of moving pixels (1 = the paper's plain BCE)
  double future = 10.0;         // omega on every loss of a future frame
  double huber_delta = 0.1;     // Huber delta on normalised relative translations
  double conf_threshold = 0.05; // confidence target: depth-normalised point error below this
  double photometric = 1.0;     // self-supervised reprojection on real video (photometric_loss.h)
  // omega of the photometric term's future frames. The paper's 10 gives the predicted frames'
  // warps, the hardest to explain, ten elevenths of the term's weight, and the observed frames'
  // depth, which every later step fuses, a small share of its gradient.
  double photometric_future = 10.0;
  double ssim = 0.85;
  double smoothness = 1e-3;
  double geometry = 0.0;        // depth consistency between neighbouring real frames (photometric_loss.h)
  double rays = 0.0;            // centred-pinhole rays on frames without a geometry teacher (pinhole_loss.h)
  Warp warp = Warp::kProjected; // how the photometric term moves a pixel into its neighbour
  double road_geometry = 0.0;   // road-plane and road-contact depth on frames without a geometry teacher (road_geometry_loss.h)
  RoadWeighting road_weighting = RoadWeighting::kPerPixel;
  // road, vehicle, person, traffic light, traffic sign, sky, background
  std::array<double, 7> class_weights{0.5, 1.2, 1.6, 1.8, 1.8, 0.3, 0.2};
};

// Which terms are on; the paper's stages switch them on in order.
struct ActiveLosses {
  bool points = true, confidence = true, pose = true, segmentation = false, motion = false;
  bool photometric = true;  // geometry and pose from real video, in every stage like the geometry terms
  bool rays = true;         // pinhole rays wherever there is no geometry teacher, in every stage
};

// One scalar tensor per term, each already combined as current + omega * future and multiplied by
// its weight; total is their sum. A term that is off is a zero tensor.
struct LossTerms {
  torch::Tensor total, points, confidence, pose, segmentation, motion, photometric, rays, road;
  static const std::vector<std::string>& names();  // "points", "confidence", ... (not "total")
  std::vector<double> values() const;              // in names() order
};

// Per-clip normalisation and alignment: target mean distance [B] and optimal scale s* [B].
struct ScaleAlignment {
  torch::Tensor target_scale, student_scale;
};
ScaleAlignment align_scales(const torch::Tensor& student_points, const TeacherTargets& targets);

// Depth-weighted L1 point loss and confidence BCE per frame; the target is normalised, the student
// aligned by s*.
torch::Tensor point_loss(const StudentOutputs& student, const TeacherTargets& targets, const ScaleAlignment& align);
torch::Tensor confidence_loss(const StudentOutputs& student, const TeacherTargets& targets,
                              const ScaleAlignment& align, double threshold);
// Class-weighted BCE: each pixel's per-class BCE terms are weighted by the class weight of its
// target (soft targets: the target-probability-weighted mean of the class weights), averaged over
// pixels (not divided by the weights, so a weight scales the loss directly).
torch::Tensor segmentation_loss(const torch::Tensor& logits, const torch::Tensor& target,
                                const std::array<double, 7>& class_weights);
// Partial-label cross-entropy: minus the log of the summed softmax probability of the classes the
// label allows (one class: plain cross-entropy; CamVid's sign-or-light: either is right), weighted
// by the mean class weight of the allowed classes. Pixels with no allowed class are left out.
// Returns the per-frame mean over labelled pixels [B,F] and, in `labelled_frames`, 1 for frames
// that have any label.
torch::Tensor partial_label_loss(const torch::Tensor& logits, const torch::Tensor& allowed,
                                 const std::array<double, 7>& class_weights, torch::Tensor* labelled_frames);
torch::Tensor motion_loss(const torch::Tensor& logits, const torch::Tensor& target, double pos_weight = 1.0);
// Motion from semantic labels alone (CamVid has no motion labels): a pixel whose label allows only
// classes that cannot move (recon/semantics.h can_move) is static, BCE towards 0; vehicles and
// people may or may not move and teach nothing. Per-frame mean over those pixels [B,F]; in
// `labelled_frames`, 1 for frames that have any. lfg_loss uses it when a batch has partial labels
// and no motion targets.
torch::Tensor static_motion_loss(const torch::Tensor& logits, const torch::Tensor& allowed, torch::Tensor* labelled_frames);

// Relative pose loss over all frame pairs i < j: geodesic angle (radians) between the relative
// rotations plus translation * Huber on the normalised relative translations. Returns
// [B, pairs] and fills pair_is_future (pairs touching a future frame) when given.
torch::Tensor pose_pair_loss(const StudentOutputs& student, const TeacherTargets& targets,
                             const ScaleAlignment& align, const LossWeights& weights, int observed,
                             std::vector<bool>* pair_is_future = nullptr);

// The whole objective for clips with `observed` observed frames.
LossTerms lfg_loss(const StudentOutputs& student, const TeacherTargets& targets, const LossWeights& weights,
                   const ActiveLosses& active, int observed);

}  // namespace lfg::train
