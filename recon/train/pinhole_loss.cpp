#include "recon/train/pinhole_loss.h"

#include <torch/torch.h>

#include "recon/train/photometric_loss.h"

namespace lfg::train {

torch::Tensor pinhole_loss(const torch::Tensor& local_points, const torch::Tensor& known_focal) {
  const int64_t b = local_points.size(0), f = local_points.size(1);
  const int64_t h = local_points.size(2), w = local_points.size(3);
  const torch::Tensor points = local_points.reshape({b * f, h, w, 3});
  // The fit is a target, not a path for gradients: the rays move towards it, it does not move to them.
  const torch::Tensor implied = implied_focal(points).clamp(kPinholeMinFocal * w, kPinholeMaxFocal * w);
  const torch::Tensor known = known_focal.defined() ? known_focal.repeat_interleave(f) : known_focal;
  const torch::Tensor focal = known_or(known, implied).view({b * f, 1, 1});
  const torch::Tensor u = (torch::arange(w, points.options()) - (w - 1) * 0.5).view({1, 1, w});
  const torch::Tensor v = (torch::arange(h, points.options()) - (h - 1) * 0.5).view({1, h, 1});
  const torch::Tensor z = points.select(-1, 2).clamp_min(1e-3);
  const torch::Tensor error = (points.select(-1, 0) / z - u / focal).abs() + (points.select(-1, 1) / z - v / focal).abs();
  return error.mean({1, 2}).view({b, f});
}

}  // namespace lfg::train
