// Building blocks of the pi3 / LFG network (see net.h). The operation order follows the reference
// implementation so float32 results agree to rounding.
#include <cmath>

#include "recon/model/net.h"

namespace lfg::net {
namespace F = torch::nn::functional;
using torch::indexing::None;
using torch::indexing::Slice;

namespace {

// Bound on the number of attention scores alive at once (128 MB in float32).
constexpr int64_t kScoreBudget = int64_t(1) << 25;

torch::nn::LayerNorm layer_norm(int64_t width, double eps) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).eps(eps));
}

Tensor attend_block(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask) {
  Tensor scores = torch::matmul(q, k.transpose(-2, -1));
  if (mask.defined()) scores = scores + mask;
  return torch::matmul(torch::softmax(scores, -1), v);
}

}  // namespace

Tensor chunked_attention(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask) {
  const int64_t lq = q.size(-2), lk = k.size(-2), d = q.size(-1);
  const auto batch_shape = q.sizes().slice(0, q.dim() - 2);
  int64_t groups = 1;
  for (int64_t s : batch_shape) groups *= s;
  if (groups * lq * lk <= kScoreBudget) return attend_block(q, k, v, mask);

  auto out_shape = q.sizes().vec();
  out_shape.back() = v.size(-1);
  const Tensor qf = q.reshape({groups, lq, d}), kf = k.reshape({groups, lk, d}), vf = v.reshape({groups, lk, v.size(-1)});
  std::vector<Tensor> parts;
  if (lq * lk <= kScoreBudget) {  // whole (batch, head) groups per chunk
    const int64_t step = std::max<int64_t>(1, kScoreBudget / (lq * lk));
    for (int64_t g = 0; g < groups; g += step) {
      const auto s = Slice(g, std::min(groups, g + step));
      parts.push_back(attend_block(qf.index({s}), kf.index({s}), vf.index({s}), mask));
    }
    return torch::cat(parts, 0).reshape(out_shape);
  }
  const int64_t rows = std::max<int64_t>(1, kScoreBudget / lk);  // query rows of one group per chunk
  for (int64_t g = 0; g < groups; ++g) {
    std::vector<Tensor> row_parts;
    for (int64_t r = 0; r < lq; r += rows) {
      const auto s = Slice(r, std::min(lq, r + rows));
      row_parts.push_back(attend_block(qf.index({g, s}), kf[g], vf[g], mask.defined() ? mask.index({s}) : mask));
    }
    parts.push_back(torch::cat(row_parts, 0));
  }
  return torch::stack(parts, 0).reshape(out_shape);
}

Rope make_rope(int registers, int rows, int cols, int head_dim, double freq, const torch::TensorOptions& options) {
  const int64_t half = head_dim / 2;
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat);
  // 1 / freq^(2i/half), i = 0 .. half/2 - 1, as the reference computes it.
  const Tensor inv_freq = 1.0 / torch::pow(freq, torch::arange(0, half, 2, f32) / static_cast<double>(half));
  const int64_t tokens = registers + static_cast<int64_t>(rows) * cols;
  Tensor pos_row = torch::zeros({tokens}, f32), pos_col = torch::zeros({tokens}, f32);
  const Tensor r = torch::arange(1, rows + 1, f32).repeat_interleave(cols);
  const Tensor c = torch::arange(1, cols + 1, f32).repeat({rows});
  pos_row.index_put_({Slice(registers, None)}, r);
  pos_col.index_put_({Slice(registers, None)}, c);
  auto angles = [&](const Tensor& pos) {
    const Tensor a = pos.unsqueeze(1) * inv_freq.unsqueeze(0);  // [L, half/2]
    return torch::cat({a, a}, 1);
  };
  const Tensor all = torch::cat({angles(pos_row), angles(pos_col)}, 1);  // [L, head_dim]
  return {all.cos().to(options), all.sin().to(options)};
}

Rope Rope::repeat(int64_t frames) const { return {cos.repeat({frames, 1}), sin.repeat({frames, 1})}; }

Tensor Rope::apply(const Tensor& x) const {
  // Quarters a0 a1 | a2 a3 of each head vector; rotate-half within each half: (-a1, a0 | -a3, a2).
  auto sizes = x.sizes().vec();
  const int64_t quarter = sizes.back() / 4;
  sizes.back() = 4;
  sizes.push_back(quarter);
  const Tensor p = x.reshape(sizes);
  const Tensor rotated =
      torch::stack({-p.select(-2, 1), p.select(-2, 0), -p.select(-2, 3), p.select(-2, 2)}, -2).reshape(x.sizes());
  return x * cos + rotated * sin;
}

LayerScaleImpl::LayerScaleImpl(int64_t dim) { gamma = register_parameter("gamma", torch::full({dim}, 0.01)); }

MlpImpl::MlpImpl(int64_t dim, int64_t hidden) {
  fc1 = register_module("fc1", torch::nn::Linear(dim, hidden));
  fc2 = register_module("fc2", torch::nn::Linear(hidden, dim));
}

Tensor MlpImpl::forward(const Tensor& x) { return fc2(torch::gelu(fc1(x))); }

AttentionImpl::AttentionImpl(const TransformerDims& d, bool qk_norm, double qk_eps) : heads(d.heads) {
  qkv = register_module("qkv", torch::nn::Linear(d.dim, 3 * d.dim));
  proj = register_module("proj", torch::nn::Linear(d.dim, d.dim));
  if (qk_norm) {
    q_norm = register_module("q_norm", layer_norm(d.head_dim(), qk_eps));
    k_norm = register_module("k_norm", layer_norm(d.head_dim(), qk_eps));
  }
}

Tensor AttentionImpl::forward(const Tensor& x, const Rope* rope) {
  const int64_t b = x.size(0), l = x.size(1), c = x.size(2), hd = c / heads;
  const Tensor parts = qkv(x).reshape({b, l, 3, heads, hd}).permute({2, 0, 3, 1, 4});  // [3, B, H, L, hd]
  Tensor q = parts[0], k = parts[1], v = parts[2];
  if (!q_norm.is_empty()) {
    q = q_norm(q);
    k = k_norm(k);
  }
  if (rope) {
    q = rope->apply(q);
    k = rope->apply(k);
  }
  const Tensor out = chunked_attention(q * (1.0 / std::sqrt(static_cast<double>(hd))), k, v);
  return proj(out.transpose(1, 2).reshape({b, l, c}));
}

BlockImpl::BlockImpl(const TransformerDims& d, bool qk_norm, bool layer_scale, double eps, double qk_eps) {
  norm1 = register_module("norm1", layer_norm(d.dim, eps));
  attn = register_module("attn", Attention(d, qk_norm, qk_eps));
  if (layer_scale) ls1 = register_module("ls1", LayerScale(d.dim));
  norm2 = register_module("norm2", layer_norm(d.dim, eps));
  mlp = register_module("mlp", Mlp(d.dim, d.mlp));
  if (layer_scale) ls2 = register_module("ls2", LayerScale(d.dim));
}

Tensor BlockImpl::forward(const Tensor& x, const Rope* rope) {
  Tensor a = attn(norm1(x), rope);
  if (!ls1.is_empty()) a = ls1(a);
  const Tensor y = x + a;
  Tensor m = mlp(norm2(y));
  if (!ls2.is_empty()) m = ls2(m);
  return y + m;
}

DinoEncoderImpl::DinoEncoderImpl(const ModelConfig& c) : grid(c.pos_grid) {
  const int64_t e = c.encoder.dim;
  cls_token = register_parameter("cls_token", torch::zeros({1, 1, e}));
  pos_embed = register_parameter("pos_embed", torch::zeros({1, 1 + grid * grid, e}));
  if (c.encoder_registers > 0)
    register_tokens = register_parameter("register_tokens", torch::zeros({1, c.encoder_registers, e}));
  auto patch_embed = register_module("patch_embed", std::make_shared<torch::nn::Module>());
  proj = patch_embed->register_module("proj", torch::nn::Conv2d(torch::nn::Conv2dOptions(3, e, c.patch).stride(c.patch)));
  blocks = register_module("blocks", torch::nn::ModuleList());
  for (int i = 0; i < c.encoder.depth; ++i)
    blocks->push_back(Block(c.encoder, false, true, c.layernorm_eps, c.qk_norm_eps));
  norm = register_module("norm", layer_norm(e, c.layernorm_eps));
}

Tensor DinoEncoderImpl::resized_pos_embed(int64_t rows, int64_t cols) const {
  if (rows == grid && cols == grid) return pos_embed;  // DINOv2 skips the resize for the native square grid
  const int64_t e = pos_embed.size(2);
  const Tensor table = pos_embed.to(torch::kFloat);
  const Tensor patch_grid = table.index({Slice(), Slice(1, None)}).reshape({1, grid, grid, e}).permute({0, 3, 1, 2});
  const Tensor resized = F::interpolate(patch_grid, F::InterpolateFuncOptions()
                                                        .size(std::vector<int64_t>{rows, cols})
                                                        .mode(torch::kBicubic)
                                                        .align_corners(false)
                                                        .antialias(true));
  return torch::cat({table.index({Slice(), Slice(0, 1)}), resized.permute({0, 2, 3, 1}).reshape({1, rows * cols, e})}, 1)
      .to(pos_embed.scalar_type());
}

Tensor DinoEncoderImpl::forward(const Tensor& x, Trace* trace) {
  const int64_t n = x.size(0), rows = x.size(2) / proj->options.stride()->at(0), cols = x.size(3) / proj->options.stride()->at(1);
  Tensor t = proj(x).flatten(2).transpose(1, 2);  // [N, P, C]
  t = torch::cat({cls_token.expand({n, -1, -1}), t}, 1);
  const Tensor pos = resized_pos_embed(rows, cols);
  if (trace) (*trace)["pos_embed_resized"] = pos;
  t = t + pos;
  if (register_tokens.defined())
    t = torch::cat({t.index({Slice(), Slice(0, 1)}), register_tokens.expand({n, -1, -1}), t.index({Slice(), Slice(1, None)})}, 1);
  for (const auto& block : *blocks) t = block->as<Block>()->forward(t);
  t = norm(t);
  const int64_t skip = 1 + (register_tokens.defined() ? register_tokens.size(1) : 0);
  return t.index({Slice(), Slice(skip, None)});
}

TransformerDecoderImpl::TransformerDecoderImpl(const ModelConfig& c, int64_t out_dim) {
  projects = register_module("projects", torch::nn::Linear(2 * c.decoder.dim, c.head_decoder.dim));
  blocks = register_module("blocks", torch::nn::ModuleList());
  for (int i = 0; i < c.head_decoder.depth; ++i)
    blocks->push_back(Block(c.head_decoder, false, false, c.layernorm_eps, c.qk_norm_eps));
  linear_out = register_module("linear_out", torch::nn::Linear(c.head_decoder.dim, out_dim));
}

Tensor TransformerDecoderImpl::forward(const Tensor& x, const Rope& rope) {
  Tensor h = projects(x);
  for (const auto& block : *blocks) h = block->as<Block>()->forward(h, &rope);
  return linear_out(h);
}

LinearPts3dImpl::LinearPts3dImpl(int64_t in_dim, int64_t channels, int64_t patch_size) : patch(patch_size) {
  proj = register_module("proj", torch::nn::Linear(in_dim, channels * patch * patch));
}

Tensor LinearPts3dImpl::forward(const Tensor& tokens, int64_t rows, int64_t cols) {
  const int64_t b = tokens.size(0);
  const Tensor feat = proj(tokens).transpose(-1, -2).reshape({b, -1, rows, cols});
  return torch::pixel_shuffle(feat, patch).permute({0, 2, 3, 1});  // [B, H, W, C]
}

ResConvBlockImpl::ResConvBlockImpl(int64_t dim) {
  res_conv1 = register_module("res_conv1", torch::nn::Linear(dim, dim));
  res_conv2 = register_module("res_conv2", torch::nn::Linear(dim, dim));
  res_conv3 = register_module("res_conv3", torch::nn::Linear(dim, dim));
}

Tensor ResConvBlockImpl::forward(const Tensor& x) {
  return x + torch::relu(res_conv3(torch::relu(res_conv2(torch::relu(res_conv1(x))))));
}

CameraHeadImpl::CameraHeadImpl(int64_t dim) {
  res_conv = register_module("res_conv", torch::nn::ModuleList(ResConvBlock(dim), ResConvBlock(dim)));
  more_mlps = register_module("more_mlps", torch::nn::Sequential(torch::nn::Linear(dim, dim), torch::nn::ReLU(),
                                                                 torch::nn::Linear(dim, dim), torch::nn::ReLU()));
  fc_t = register_module("fc_t", torch::nn::Linear(dim, 3));
  fc_rot = register_module("fc_rot", torch::nn::Linear(dim, 9));
}

Tensor svd_rotation(const Tensor& m9) {
  const Tensor m = F::normalize(m9.reshape({-1, 3, 3}), F::NormalizeFuncOptions().p(2).dim(-1).eps(1e-12));
  const auto [u, s, vh] = torch::linalg_svd(m.transpose(-1, -2), false);
  const Tensor v = vh.transpose(-2, -1), ut = u.transpose(-2, -1);
  const Tensor det = torch::det(torch::matmul(v, ut));
  const Tensor v_fixed = torch::cat({v.index({Slice(), Slice(), Slice(0, 2)}), v.index({Slice(), Slice(), Slice(2, 3)}) * det.view({-1, 1, 1})}, 2);
  return torch::matmul(v_fixed, ut);
}

Tensor CameraHeadImpl::forward(const Tensor& tokens, int64_t rows, int64_t cols, Trace* trace) {
  const int64_t b = tokens.size(0);
  Tensor feat = tokens;
  for (const auto& block : *res_conv) feat = block->as<ResConvBlock>()->forward(feat);
  feat = F::adaptive_avg_pool2d(feat.permute({0, 2, 1}).reshape({b, -1, rows, cols}).contiguous(),
                                F::AdaptiveAvgPool2dFuncOptions(1))
             .view({b, -1});
  feat = more_mlps->forward(feat);
  const Tensor t = fc_t(feat), r = fc_rot(feat);
  if (trace) {
    (*trace)["camera_fc_t"] = t;
    (*trace)["camera_fc_rot"] = r;
  }
  const Tensor top = torch::cat({svd_rotation(r), t.unsqueeze(-1)}, 2);  // [B, 3, 4]
  const Tensor bottom = torch::tensor({0.0f, 0.0f, 0.0f, 1.0f}, t.options()).view({1, 1, 4}).expand({b, 1, 4});
  return torch::cat({top, bottom}, 1);
}

ARBlockImpl::ARBlockImpl(const TransformerDims& d, double eps) : heads(d.heads) {
  norm1 = register_module("norm1", layer_norm(d.dim, eps));
  auto attn = register_module("attn", std::make_shared<torch::nn::Module>());
  qkv = attn->register_module("qkv", torch::nn::Linear(torch::nn::LinearOptions(d.dim, 3 * d.dim).bias(false)));
  out_proj = attn->register_module("out_proj", torch::nn::Linear(d.dim, d.dim));
  norm2 = register_module("norm2", layer_norm(d.dim, eps));
  mlp = register_module("mlp", torch::nn::Sequential(torch::nn::Linear(d.dim, d.mlp), torch::nn::GELU(),
                                                     torch::nn::Dropout(0.1), torch::nn::Linear(d.mlp, d.dim),
                                                     torch::nn::Dropout(0.1)));
}

Tensor ARBlockImpl::forward(const Tensor& x, Tensor& k_cache, Tensor& v_cache) {
  const int64_t s = x.size(0), l = x.size(1), d = x.size(2), hd = d / heads;
  const Tensor parts = qkv(norm1(x)).reshape({s, l, 3, heads, hd}).permute({2, 0, 3, 1, 4});
  const Tensor q = parts[0];
  Tensor k = parts[1], v = parts[2];
  const int64_t past = k_cache.defined() ? k_cache.size(2) : 0;
  if (past > 0) {
    k = torch::cat({k_cache, k}, 2);
    v = torch::cat({v_cache, v}, 2);
  }
  k_cache = k;
  v_cache = v;
  // Query i (frame past + i) sees keys j <= past + i.
  Tensor mask;
  if (l > 1) {
    mask = torch::full({l, past + l}, -std::numeric_limits<float>::infinity(), x.options()).triu(past + 1);
  }
  const Tensor out = chunked_attention(q * (1.0 / std::sqrt(static_cast<double>(hd))), k, v, mask);
  const Tensor y = x + out_proj(out.transpose(1, 2).reshape({s, l, d}));
  return y + mlp->forward(norm2(y));
}

ARTransformerImpl::ARTransformerImpl(const ModelConfig& c) {
  auto pe = register_module("temporal_pos_embed", std::make_shared<torch::nn::Module>());
  temporal_embed = pe->register_parameter("temporal_embed", torch::zeros({c.ar_max_frames, c.ar.dim}));
  spatial_embed = pe->register_parameter("spatial_embed", torch::zeros({c.ar_spatial_rows, c.ar.dim}));
  temporal_scale = pe->register_parameter("temporal_scale", torch::ones({1}));
  spatial_scale = pe->register_parameter("spatial_scale", torch::ones({1}));
  blocks = register_module("blocks", torch::nn::ModuleList());
  for (int i = 0; i < c.ar.depth; ++i) blocks->push_back(ARBlock(c.ar, c.ar_layernorm_eps));
  norm = register_module("norm", layer_norm(c.ar.dim, c.ar_layernorm_eps));
}

Tensor ARTransformerImpl::forward(const Tensor& x, int64_t tokens_per_frame, ARCache& cache) {
  const int64_t s = x.size(0), l = x.size(1), d = x.size(2), t0 = cache.frames;
  if (t0 + l > temporal_embed.size(0))
    throw std::runtime_error("the AR temporal table holds " + std::to_string(temporal_embed.size(0)) +
                             " frames; the rollout needs " + std::to_string(t0 + l));
  const Tensor spatial_index =
      torch::arange(tokens_per_frame, torch::TensorOptions().dtype(torch::kLong).device(x.device())).remainder(spatial_embed.size(0));
  const Tensor temporal = temporal_scale * temporal_embed.index({Slice(t0, t0 + l)});             // [L, D]
  const Tensor spatial = spatial_scale * spatial_embed.index_select(0, spatial_index);            // [T, D]
  const Tensor encoding = temporal.unsqueeze(0) + spatial.unsqueeze(1);                           // [T, L, D]
  Tensor h = (x.view({s / tokens_per_frame, tokens_per_frame, l, d}) + encoding.unsqueeze(0)).view({s, l, d});
  cache.k.resize(blocks->size());
  cache.v.resize(blocks->size());
  for (size_t i = 0; i < blocks->size(); ++i) h = blocks[i]->as<ARBlock>()->forward(h, cache.k[i], cache.v[i]);
  cache.frames += l;
  return norm(h);
}

Tensor ARTransformerImpl::rollout(const Tensor& observed, int64_t future, int64_t tokens_per_frame, bool kv_cache) {
  std::vector<Tensor> generated;
  Tensor sequence = observed;
  ARCache cache;
  for (int64_t step = 0; step < future; ++step) {
    Tensor out;
    if (kv_cache && step > 0) {
      out = forward(generated.back().unsqueeze(1), tokens_per_frame, cache);
    } else {
      cache = ARCache{};
      out = forward(sequence, tokens_per_frame, cache);
    }
    generated.push_back(out.select(1, out.size(1) - 1));
    if (!kv_cache) sequence = torch::cat({sequence, generated.back().unsqueeze(1)}, 1);
  }
  return torch::stack(generated, 1);
}

}  // namespace lfg::net
