#include "recon/train/batch.h"

#include <torch/torch.h>

#include <algorithm>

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

torch::Tensor rgb_tensor(const cv::Mat& rgb, int64_t h, int64_t w, const std::string& description) {
  if (rgb.rows != h || rgb.cols != w || rgb.type() != CV_8UC3 || !rgb.isContinuous())
    throw Error("make_batch: " + description + " has a frame of another size or type than the batch's");
  return torch::from_blob(rgb.data, {h, w, 3}, torch::kUInt8).permute({2, 0, 1}).to(torch::kFloat) / 255.0;
}

// [N,3,H,W] the student's frames.
torch::Tensor student_tensor(const TrainSample& s, int64_t h, int64_t w) {
  std::vector<torch::Tensor> frames;
  for (const cv::Mat& rgb : s.student) frames.push_back(rgb_tensor(rgb, h, w, s.description));
  return torch::stack(frames);
}

// [F,3,H,W] the un-augmented images of all frames (photometric targets).
torch::Tensor image_tensor(const TrainSample& s, int64_t h, int64_t w) {
  std::vector<torch::Tensor> frames;
  for (const PredictedFrame& fr : s.teacher) {
    if (fr.image.size() != static_cast<size_t>(h * w * 3))
      throw Error("make_batch: " + s.description + " has a frame image of another size than the batch's");
    const cv::Mat rgb(static_cast<int>(h), static_cast<int>(w), CV_8UC3, const_cast<uint8_t*>(fr.image.data()));
    frames.push_back(rgb_tensor(rgb, h, w, s.description));
  }
  return torch::stack(frames);
}

// [F,H,W,7] allowed-class masks as 0/1 floats (a frame without labels: all 0).
torch::Tensor allowed_tensor(const TrainSample& s, int64_t h, int64_t w) {
  if (s.allowed.size() != s.teacher.size())
    throw Error("make_batch: " + s.description + " has labels for another number of frames than it has");
  const torch::Tensor bits = torch::tensor(std::vector<int64_t>{1, 2, 4, 8, 16, 32, 64}, torch::kLong);
  std::vector<torch::Tensor> frames;
  for (const cv::Mat& mask : s.allowed) {
    if (mask.empty()) {
      frames.push_back(torch::zeros({h, w, kNumClasses}));
      continue;
    }
    if (mask.rows != h || mask.cols != w || mask.type() != CV_8U || !mask.isContinuous())
      throw Error("make_batch: " + s.description + " has a label mask of another size or type than the batch's");
    const torch::Tensor m = torch::from_blob(mask.data, {h, w, 1}, torch::kUInt8).to(torch::kLong);
    frames.push_back((torch::bitwise_and(m, bits) > 0).to(torch::kFloat));
  }
  return torch::stack(frames);
}

}  // namespace

Batch make_batch(const std::vector<TrainSample>& samples) {
  if (samples.empty()) throw Error("make_batch: no samples");
  const TrainSample& first = samples.front();
  const int64_t n = static_cast<int64_t>(first.student.size()), f = static_cast<int64_t>(first.teacher.size());
  const int64_t h = first.student.front().rows, w = first.student.front().cols;
  const bool geometry = !first.teacher.front().local_points.empty();
  const bool partial = !first.allowed.empty(), photometric = first.photometric;
  // Semantic (motion) targets when every frame of every sample has them, with or without geometry:
  // real video has the street teacher's classes but no geometry teacher.
  bool semantics = true, motion = true;
  std::vector<torch::Tensor> images, points, valid, poses, sem, mot, allowed, frames;
  for (const TrainSample& s : samples) {
    if (static_cast<int64_t>(s.student.size()) != n || static_cast<int64_t>(s.teacher.size()) != f)
      throw Error("make_batch: " + s.description + " has other frame counts than " + first.description);
    if (!s.allowed.empty() != partial || s.photometric != photometric)
      throw Error("make_batch: " + s.description + " is another kind of sample than " + first.description);
    if (partial) allowed.push_back(allowed_tensor(s, h, w));
    if (photometric) frames.push_back(image_tensor(s, h, w));
    images.push_back(student_tensor(s, h, w));
    std::vector<torch::Tensor> p, v, T, se, mo;
    for (const PredictedFrame& fr : s.teacher) {
      semantics = semantics && fr.has_semantics();
      motion = motion && fr.has_motion();
      if (semantics) se.push_back(map_tensor(fr.semantics, {h, w, kNumClasses}));
      if (motion) mo.push_back(map_tensor(fr.motion, {h, w}));
      if (!geometry) {
        if (!fr.local_points.empty())
          throw Error("make_batch: " + s.description + " has geometry targets, " + first.description + " has none");
        continue;
      }
      if (fr.local_points.size() != static_cast<size_t>(h * w * 3) || fr.confidence.size() != static_cast<size_t>(h * w))
        throw Error("make_batch: " + s.description + " has a teacher frame without geometry of the student's size");
      p.push_back(map_tensor(fr.local_points, {h, w, 3}));
      v.push_back((map_tensor(fr.confidence, {h, w}) > s.min_confidence).to(torch::kFloat));
      T.push_back(pose_tensor(fr.cam_to_world));
    }
    if (geometry) {
      points.push_back(torch::stack(p));
      valid.push_back(torch::stack(v));
      poses.push_back(torch::stack(T));
    }
    if (semantics) sem.push_back(torch::stack(se));
    if (motion) mot.push_back(torch::stack(mo));
  }
  Batch b;
  b.images = torch::stack(images);
  if (geometry) {
    b.targets.local_points = torch::stack(points);
    b.targets.valid = torch::stack(valid);
    b.targets.poses = torch::stack(poses);
  }
  if (partial) b.targets.allowed = torch::stack(allowed);
  if (photometric) b.targets.frames = torch::stack(frames);
  std::vector<float> focal;
  for (const TrainSample& s : samples) focal.push_back(static_cast<float>(s.focal));
  if (std::any_of(focal.begin(), focal.end(), [](float x) { return x > 0; })) b.targets.focal = torch::tensor(focal);
  if (semantics) b.targets.semantics = torch::stack(sem);
  if (motion) b.targets.motion = torch::stack(mot);
  b.observed = static_cast<int>(n);
  return b;
}

Batch to_device(Batch b, const torch::Device& device) {
  for (torch::Tensor* t : {&b.images, &b.targets.local_points, &b.targets.valid, &b.targets.poses, &b.targets.semantics,
                           &b.targets.motion, &b.targets.allowed, &b.targets.frames, &b.targets.focal})
    if (t->defined()) *t = t->to(device);
  return b;
}

}  // namespace lfg::train
