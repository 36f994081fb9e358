#include "recon/model/fine_head.h"

#include "recon/model/espnet_layout.h"

namespace lfg::net {
namespace F = torch::nn::functional;
using torch::Tensor;

namespace {

torch::nn::Conv2d conv(int64_t in, int64_t out, int64_t kernel) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).padding(kernel / 2));
}

Tensor resized(const Tensor& x, int64_t height, int64_t width) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{height, width})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

Tensor up_to(const Tensor& x, const Tensor& like) { return resized(x, like.size(2), like.size(3)); }

Tensor extend(const Tensor& x, int64_t batch, int64_t observed, int64_t frames) {
  if (frames == observed) return x;
  const auto rest = x.sizes().slice(1).vec();
  std::vector<int64_t> per_sequence{batch, observed};
  per_sequence.insert(per_sequence.end(), rest.begin(), rest.end());
  const Tensor v = x.view(per_sequence);
  std::vector<int64_t> repeated{batch, frames - observed};
  repeated.insert(repeated.end(), rest.begin(), rest.end());
  const Tensor last = v.narrow(1, observed - 1, 1).expand(repeated);
  std::vector<int64_t> flat{batch * frames};
  flat.insert(flat.end(), rest.begin(), rest.end());
  return torch::cat({v, last}, 1).reshape(flat);
}

}  // namespace

FineSkips FineSkips::extended(int64_t batch, int64_t observed, int64_t frames) const {
  return {extend(at16, batch, observed, frames), extend(at8, batch, observed, frames), extend(at4, batch, observed, frames)};
}

FineSkipProjectionImpl::FineSkipProjectionImpl(int64_t width) {
  level4 = register_module("level4", conv(espnet::kLevelChannels[3], width, 1));
  level3 = register_module("level3", conv(espnet::kLevelChannels[2], width, 1));
  level2 = register_module("level2", conv(espnet::kLevelChannels[1], width / 2, 1));
}

FineSkips FineSkipProjectionImpl::forward(const espnet::EncoderLevels& levels) {
  return {level4(levels.level4), level3(levels.level3), level2(levels.level2)};
}

FineHeadImpl::FineHeadImpl(int64_t in_dim, int64_t width, int64_t channels) {
  const int64_t half = width / 2;
  proj = register_module("proj", torch::nn::Linear(in_dim, width));
  refine16 = register_module("refine16", conv(width, width, 3));
  refine8 = register_module("refine8", conv(width, width, 3));
  narrow = register_module("narrow", conv(width, half, 1));
  refine4 = register_module("refine4", conv(half, half, 3));
  out = register_module("out", conv(half, channels, 1));
}

Tensor FineHeadImpl::forward(const Tensor& tokens, int64_t rows, int64_t cols, const FineSkips& skips, int64_t height,
                             int64_t width) {
  const int64_t f = tokens.size(0);
  Tensor x = proj(tokens).transpose(1, 2).reshape({f, -1, rows, cols});
  x = torch::relu(refine16(up_to(x, skips.at16) + skips.at16));
  x = torch::relu(refine8(up_to(x, skips.at8) + skips.at8));
  x = torch::relu(refine4(narrow(up_to(x, skips.at4)) + skips.at4));
  return resized(out(x), height, width).permute({0, 2, 3, 1});
}

}  // namespace lfg::net
