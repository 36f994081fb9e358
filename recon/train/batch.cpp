#include "recon/train/batch.h"

#include <torch/torch.h>

#include "recon/error.h"
#include "recon/semantics.h"

namespace lfg::train {
namespace {

torch::Tensor map_tensor(const std::vector<float>& values, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(values.data()), shape, torch::kFloat).clone();
}

torch::Tensor pose_tensor(const Eigen::Matrix4f& m) {
  torch::Tensor t = torch::empty({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t[r][c] = m(r, c);
  return t;
}

}  // namespace

Batch make_batch(const std::vector<TrainSample>& samples) {
  if (samples.empty()) throw Error("make_batch: no samples");
  const TrainSample& first = samples.front();
  const int64_t n = static_cast<int64_t>(first.student.size()), f = static_cast<int64_t>(first.teacher.size());
  const int64_t h = first.student.front().rows, w = first.student.front().cols;
  bool semantics = true, motion = true;
  std::vector<torch::Tensor> images, points, valid, poses, sem, mot;
  for (const TrainSample& s : samples) {
    if (static_cast<int64_t>(s.student.size()) != n || static_cast<int64_t>(s.teacher.size()) != f)
      throw Error("make_batch: " + s.description + " has other frame counts than " + first.description);
    std::vector<torch::Tensor> frames;
    for (const cv::Mat& rgb : s.student) {
      if (rgb.rows != h || rgb.cols != w || rgb.type() != CV_8UC3 || !rgb.isContinuous())
        throw Error("make_batch: " + s.description + " has a student frame of another size or type");
      frames.push_back(torch::from_blob(rgb.data, {h, w, 3}, torch::kUInt8).permute({2, 0, 1}).to(torch::kFloat) / 255.0);
    }
    images.push_back(torch::stack(frames));
    std::vector<torch::Tensor> p, v, T, se, mo;
    for (const PredictedFrame& fr : s.teacher) {
      p.push_back(map_tensor(fr.local_points, {h, w, 3}));
      v.push_back((map_tensor(fr.confidence, {h, w}) > s.min_confidence).to(torch::kFloat));
      T.push_back(pose_tensor(fr.cam_to_world));
      semantics = semantics && fr.has_semantics();
      motion = motion && fr.has_motion();
      if (semantics) se.push_back(map_tensor(fr.semantics, {h, w, kNumClasses}));
      if (motion) mo.push_back(map_tensor(fr.motion, {h, w}));
    }
    points.push_back(torch::stack(p));
    valid.push_back(torch::stack(v));
    poses.push_back(torch::stack(T));
    if (semantics) sem.push_back(torch::stack(se));
    if (motion) mot.push_back(torch::stack(mo));
  }
  Batch b;
  b.images = torch::stack(images);
  b.targets.local_points = torch::stack(points);
  b.targets.valid = torch::stack(valid);
  b.targets.poses = torch::stack(poses);
  if (semantics) b.targets.semantics = torch::stack(sem);
  if (motion) b.targets.motion = torch::stack(mot);
  b.observed = static_cast<int>(n);
  return b;
}

Batch to_device(Batch b, const torch::Device& device) {
  for (torch::Tensor* t : {&b.images, &b.targets.local_points, &b.targets.valid, &b.targets.poses, &b.targets.semantics,
                           &b.targets.motion})
    if (t->defined()) *t = t->to(device);
  return b;
}

}  // namespace lfg::train
