#include "recon/train/road_geometry_loss.h"

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "recon/fusion/road_depth.h"
#include "recon/semantics.h"

namespace lfg::train {
namespace {

constexpr double kMinDepth = 1e-3;
// Classes outside SemanticClass (-1: unknown) as fusion reads them: neither road nor anything on it.
constexpr uint8_t kUnknownClass = 255;

}  // namespace

torch::Tensor road_geometry_targets(const torch::Tensor& points_in, const torch::Tensor& classes_in) {
  const torch::Tensor points = points_in.detach().to(torch::kCPU, torch::kFloat).contiguous();
  const torch::Tensor classes = classes_in.to(torch::kCPU, torch::kLong).contiguous();
  const int64_t h = points.size(0), w = points.size(1);
  const std::vector<float> local(points.data_ptr<float>(), points.data_ptr<float>() + points.numel());
  std::vector<uint8_t> labels(static_cast<size_t>(h * w));
  const int64_t* c = classes.data_ptr<int64_t>();
  for (size_t i = 0; i < labels.size(); ++i)
    labels[i] = c[i] >= 0 && c[i] < kNumClasses ? static_cast<uint8_t>(c[i]) : kUnknownClass;
  std::vector<float> target = fusion::road_depth_targets(local, labels.data(), static_cast<int>(w), static_cast<int>(h));
  return torch::from_blob(target.data(), {h, w}, torch::kFloat).clone();
}

torch::Tensor road_geometry_loss(const torch::Tensor& local_points, const torch::Tensor& classes,
                                 RoadWeighting weighting, torch::Tensor* has_target) {
  const int64_t b = local_points.size(0), f = local_points.size(1);
  std::vector<torch::Tensor> targets;
  for (int64_t i = 0; i < b; ++i)
    for (int64_t j = 0; j < f; ++j) targets.push_back(road_geometry_targets(local_points[i][j], classes[i][j]));
  const torch::Tensor target =
      torch::stack(targets).view({b, f, local_points.size(2), local_points.size(3)}).to(local_points.options());
  const torch::Tensor mask = (target > 0).to(local_points.scalar_type());
  const torch::Tensor z = local_points.select(-1, 2).clamp_min(kMinDepth);
  const torch::Tensor error = (torch::log(z) - torch::log(target.clamp_min(kMinDepth))).abs() * mask;
  const torch::Tensor count = mask.sum({2, 3});
  if (has_target) *has_target = (count > 0).to(local_points.scalar_type());
  if (weighting == RoadWeighting::kPerPixel) return error.sum({2, 3}) / count.clamp_min(1.0);
  const torch::Tensor row_count = mask.sum(3);  // [B,F,H]
  const torch::Tensor row_mean = error.sum(3) / row_count.clamp_min(1.0);
  return row_mean.sum(2) / (row_count > 0).to(local_points.scalar_type()).sum(2).clamp_min(1.0);
}

}  // namespace lfg::train
