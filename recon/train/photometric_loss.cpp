#include "recon/train/photometric_loss.h"

#include <torch/torch.h>

namespace lfg::train {
namespace F = torch::nn::functional;
using torch::indexing::Slice;

namespace {

constexpr double kMinDepth = 1e-3;

// Pixel coordinates relative to the image centre (pixel centres at 0..W-1), each [H,W].
std::pair<torch::Tensor, torch::Tensor> centred_grid(int64_t h, int64_t w, const torch::TensorOptions& o) {
  const torch::Tensor u = torch::arange(w, o) - (w - 1) * 0.5, v = torch::arange(h, o) - (h - 1) * 0.5;
  return {u.view({1, w}).expand({h, w}), v.view({h, 1}).expand({h, w})};
}

torch::Tensor ssim_distance(const torch::Tensor& a, const torch::Tensor& b) {
  auto pool = [](const torch::Tensor& x) {
    return F::avg_pool2d(F::pad(x, F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReflect)),
                         F::AvgPool2dFuncOptions(3).stride(1));
  };
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  const torch::Tensor mu_a = pool(a), mu_b = pool(b);
  const torch::Tensor var_a = pool(a * a) - mu_a * mu_a, var_b = pool(b * b) - mu_b * mu_b;
  const torch::Tensor cov = pool(a * b) - mu_a * mu_b;
  const torch::Tensor ssim = (2 * mu_a * mu_b + c1) * (2 * cov + c2) / ((mu_a * mu_a + mu_b * mu_b + c1) * (var_a + var_b + c2));
  return ((1 - ssim) * 0.5).clamp(0, 1);
}

// Edge-aware smoothness of the mean-normalised inverse depth: depth [B,H,W], image [B,3,H,W] -> [B].
torch::Tensor smoothness(const torch::Tensor& depth, const torch::Tensor& image) {
  torch::Tensor disp = 1.0 / depth.clamp_min(kMinDepth);
  disp = disp / disp.mean({1, 2}, true).clamp_min(1e-9);
  const torch::Tensor dx = (disp.index({Slice(), Slice(), Slice(1)}) - disp.index({Slice(), Slice(), Slice(0, -1)})).abs();
  const torch::Tensor dy = (disp.index({Slice(), Slice(1)}) - disp.index({Slice(), Slice(0, -1)})).abs();
  const torch::Tensor ix =
      (image.index({Slice(), Slice(), Slice(), Slice(1)}) - image.index({Slice(), Slice(), Slice(), Slice(0, -1)})).abs().mean(1);
  const torch::Tensor iy =
      (image.index({Slice(), Slice(), Slice(1)}) - image.index({Slice(), Slice(), Slice(0, -1)})).abs().mean(1);
  return (dx * torch::exp(-ix)).mean({1, 2}) + (dy * torch::exp(-iy)).mean({1, 2});
}

}  // namespace

torch::Tensor photometric_error(const torch::Tensor& a, const torch::Tensor& b, double ssim_weight) {
  return ssim_weight * ssim_distance(a, b).mean(1) + (1 - ssim_weight) * (a - b).abs().mean(1);
}

torch::Tensor implied_focal(const torch::Tensor& points) {
  const int64_t h = points.size(1), w = points.size(2);
  const auto [u, v] = centred_grid(h, w, points.options());
  const torch::Tensor z = points.select(-1, 2).clamp_min(kMinDepth);
  const torch::Tensor x = points.select(-1, 0) / z, y = points.select(-1, 1) / z;
  const torch::Tensor f = (x * u + y * v).sum({1, 2}) / (x * x + y * y).sum({1, 2}).clamp_min(1e-9);
  // An untrained student may imply no sensible camera: keep the focal between 0.2 and 5 widths.
  return f.clamp(0.2 * w, 5.0 * w).detach();
}

torch::Tensor known_or(const torch::Tensor& known_focal, const torch::Tensor& fallback) {
  if (!known_focal.defined()) return fallback;
  const torch::Tensor known = known_focal.to(fallback.options());
  return torch::where(known > 0, known, fallback);
}

namespace {

// Where each target pixel lands in the source camera: the grid_sample grid [B,H,W,2] and the
// point's depth in the source frame [B,H,W].
struct SourceProjection {
  torch::Tensor grid, depth;
};
SourceProjection project_into_source(const torch::Tensor& target_points, const torch::Tensor& target_to_source,
                                     const torch::Tensor& source_focal, Warp warp) {
  const int64_t b = target_points.size(0), h = target_points.size(1), w = target_points.size(2);
  const torch::Tensor R = target_to_source.index({Slice(), Slice(0, 3), Slice(0, 3)});
  const torch::Tensor t = target_to_source.index({Slice(), Slice(0, 3), 3});
  const torch::Tensor own = target_points.reshape({b, -1, 3});
  const torch::Tensor p = torch::matmul(own, R.transpose(1, 2)) + t.unsqueeze(1);
  const torch::Tensor f = source_focal.view({b, 1});
  const torch::Tensor z = p.select(-1, 2).clamp_min(kMinDepth);
  torch::Tensor u = f * p.select(-1, 0) / z, v = f * p.select(-1, 1) / z;  // centred pixels
  if (warp == Warp::kResidual) {
    // Where the same pinhole puts the point in its own camera; the difference is the motion alone.
    const torch::Tensor z_own = own.select(-1, 2).clamp_min(kMinDepth);
    const auto [pixel_u, pixel_v] = centred_grid(h, w, target_points.options());
    u = u - f * own.select(-1, 0) / z_own + pixel_u.reshape({1, -1});
    v = v - f * own.select(-1, 1) / z_own + pixel_v.reshape({1, -1});
  }
  u = u + (w - 1) * 0.5;
  v = v + (h - 1) * 0.5;
  return {torch::stack({u / (w - 1) * 2 - 1, v / (h - 1) * 2 - 1}, -1).view({b, h, w, 2}), z.view({b, h, w})};
}

torch::Tensor sample(const torch::Tensor& image, const torch::Tensor& grid) {
  return F::grid_sample(image,
                        grid, F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kBorder).align_corners(true));
}

}  // namespace

torch::Tensor warp_source(const torch::Tensor& source, const torch::Tensor& target_points,
                          const torch::Tensor& target_to_source, const torch::Tensor& source_focal, Warp warp) {
  return sample(source, project_into_source(target_points, target_to_source, source_focal, warp).grid);
}

torch::Tensor depth_inconsistency(const torch::Tensor& source_points, const torch::Tensor& target_points,
                                  const torch::Tensor& target_to_source, const torch::Tensor& source_focal, Warp warp) {
  const SourceProjection proj = project_into_source(target_points, target_to_source, source_focal, warp);
  const torch::Tensor source_depth =
      sample(source_points.select(-1, 2).clamp_min(kMinDepth).unsqueeze(1), proj.grid).squeeze(1);
  // Pixels that leave the source image compare against its border: they teach nothing.
  const torch::Tensor inside = (proj.grid.abs() <= 1).all(-1).to(proj.depth.scalar_type());
  const torch::Tensor diff = (proj.depth - source_depth).abs() / (proj.depth + source_depth);
  return (diff * inside).sum({1, 2}) / inside.sum({1, 2}).clamp_min(1.0);
}

torch::Tensor photometric_loss(const torch::Tensor& local_points, const torch::Tensor& poses,
                               const torch::Tensor& frames, const PhotometricWeights& weights,
                               const torch::Tensor& known_focal) {
  const int64_t nf = local_points.size(1);
  std::vector<torch::Tensor> per_frame;
  for (int64_t t = 0; t < nf; ++t) {
    const torch::Tensor target = frames.select(1, t), points = local_points.select(1, t);
    std::vector<torch::Tensor> errors;  // warped sources, then the un-warped ones (auto-masking)
    std::vector<torch::Tensor> identity;
    std::vector<torch::Tensor> consistency;  // per source, [B]
    for (int64_t s : {t - 1, t + 1}) {
      if (s < 0 || s >= nf) continue;
      const torch::Tensor to_source = torch::matmul(torch::inverse(poses.select(1, s)), poses.select(1, t));
      const torch::Tensor focal = known_or(known_focal, implied_focal(local_points.select(1, s)));
      const torch::Tensor warped = warp_source(frames.select(1, s), points, to_source, focal, weights.warp);
      errors.push_back(photometric_error(warped, target, weights.ssim));
      if (weights.geometry > 0)
        consistency.push_back(depth_inconsistency(local_points.select(1, s), points, to_source, focal, weights.warp));
      // A hair above the warped error on ties, so a perfectly static pixel counts as "unchanged".
      identity.push_back(photometric_error(frames.select(1, s), target, weights.ssim) + 1e-5);
    }
    if (errors.empty()) {  // a one-frame clip has nothing to rebuild from
      per_frame.push_back(torch::zeros({local_points.size(0)}, local_points.options()));
      continue;
    }
    errors.insert(errors.end(), identity.begin(), identity.end());
    const torch::Tensor reprojection = std::get<0>(torch::stack(errors, 1).min(1)).mean({1, 2});
    torch::Tensor loss = reprojection + weights.smoothness * smoothness(points.select(-1, 2), target);
    if (!consistency.empty()) loss = loss + weights.geometry * torch::stack(consistency, 1).mean(1);
    per_frame.push_back(loss);
  }
  return torch::stack(per_frame, 1);
}

}  // namespace lfg::train
