// ESPNetv2's modules (see espnetv2.h). The operation order follows the authors' forward passes so
// float32 results agree with their reference outputs to rounding.
#include "recon/model/espnetv2.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "recon/error.h"
#include "recon/model/espnet_layout.h"
#include "recon/model/safetensors.h"

namespace lfg::espnet {
namespace F = torch::nn::functional;

namespace {

// The Cityscapes decoder: base width 16, so 64, 48, 32 channels, then the classes; the pyramid
// pools project to min(classes / 2, 16) = 10 channels.
constexpr int64_t kDecoderChannels[3] = {64, 48, 32};
constexpr int64_t kPyramidChannels = std::min<int64_t>(kClasses / 2, 16);
constexpr double kPyramidScales[5] = {2.0, 1.5, 1.0, 0.5, 0.1};  // the reference sorts them descending
constexpr int64_t kPyramidMinSize = 5;

torch::nn::PReLU prelu(int64_t channels) { return torch::nn::PReLU(torch::nn::PReLUOptions().num_parameters(channels)); }

Tensor resize_aligned(const Tensor& x, int64_t height, int64_t width) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{height, width})
                               .mode(torch::kBilinear)
                               .align_corners(true));
}

// The 3x3, stride-2, padding-1 average pool of the downsamplers (zero padding counted, as nn.AvgPool2d).
Tensor halve(const Tensor& x) { return F::avg_pool2d(x, F::AvgPool2dFuncOptions(3).stride(2).padding(1)); }

Tensor shuffle_channels(const Tensor& x, int64_t groups) {
  const int64_t b = x.size(0), c = x.size(1), h = x.size(2), w = x.size(3);
  return x.view({b, groups, c / groups, h, w}).transpose(1, 2).contiguous().view({b, c, h, w});
}

}  // namespace

torch::nn::Conv2d make_conv(const ConvSpec& s) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(s.in, s.out, s.kernel)
                               .stride(s.stride)
                               .padding((s.kernel - 1) / 2 * s.dilation)
                               .dilation(s.dilation)
                               .groups(s.groups)
                               .bias(s.bias));
}

EspUnitImpl::EspUnitImpl(const ConvSpec& c, bool with_bn, bool with_act) {
  conv = register_module("conv", make_conv(c));
  if (with_bn) bn = register_module("bn", torch::nn::BatchNorm2d(c.out));
  if (with_act) act = register_module("act", prelu(c.out));
}

EspUnitImpl::EspUnitImpl(int64_t channels) {
  bn = register_module("bn", torch::nn::BatchNorm2d(channels));
  act = register_module("act", prelu(channels));
}

Tensor EspUnitImpl::forward(Tensor x) {
  if (!conv.is_empty()) x = conv(x);
  if (!bn.is_empty()) x = bn(x);
  if (!act.is_empty()) x = act(x);
  return x;
}

SeqUnitImpl::SeqUnitImpl(const ConvSpec& c) {
  layers = register_module("cbr", torch::nn::Sequential(make_conv(c), torch::nn::BatchNorm2d(c.out), prelu(c.out)));
}

SeqUnitImpl::SeqUnitImpl(int64_t channels) {
  layers = register_module("br", torch::nn::Sequential(torch::nn::BatchNorm2d(channels), prelu(channels)));
}

EespImpl::EespImpl(int64_t in, int64_t out, int64_t stride_, int64_t branches, int64_t receptive_limit)
    : stride(stride_) {
  const int64_t n = out / branches;
  TORCH_CHECK(n * branches == out, "EESP: ", out, " channels do not split into ", branches, " branches");
  proj_1x1 = register_module("proj_1x1", EspUnit(ConvSpec{in, n, 1, 1, 1, branches}, true, true));
  // Branch i has a 3x3 kernel dilated to the receptive field 3 + 2i, or plain 3x3 past the level's
  // limit; sorted so the hierarchical sums run from the smallest field up.
  std::vector<int64_t> fields;
  for (int64_t i = 0; i < branches; ++i) fields.push_back(3 + 2 * i <= receptive_limit ? 3 + 2 * i : 3);
  std::sort(fields.begin(), fields.end());
  spp_dw = register_module("spp_dw", torch::nn::ModuleList());
  for (int64_t field : fields)
    spp_dw->push_back(EspUnit(ConvSpec{n, n, 3, stride, (field - 1) / 2, n}, false, false));
  conv_1x1_exp = register_module("conv_1x1_exp", EspUnit(ConvSpec{out, out, 1, 1, 1, branches}, true, false));
  br_after_cat = register_module("br_after_cat", EspUnit(out));
  module_act = register_module("module_act", prelu(out));
}

Tensor EespImpl::forward(const Tensor& x) {
  const Tensor reduced = proj_1x1(x);
  std::vector<Tensor> branches;
  for (const auto& branch : *spp_dw) {
    Tensor y = branch->as<EspUnit>()->forward(reduced);
    if (!branches.empty()) y = y + branches.back();
    branches.push_back(y);
  }
  Tensor expanded = conv_1x1_exp(br_after_cat(torch::cat(branches, 1)));
  if (stride == 2) return expanded;  // the downsampler adds the pooled input and activates
  if (expanded.sizes() == x.sizes()) expanded = expanded + x;
  return module_act(expanded);
}

DownSamplerImpl::DownSamplerImpl(int64_t in, int64_t out, int64_t branches, int64_t receptive_limit) {
  eesp = register_module("eesp", Eesp(in, out - in, 2, branches, receptive_limit));
  inp_reinf = register_module(
      "inp_reinf", torch::nn::Sequential(EspUnit(ConvSpec{kImageChannels, kImageChannels, 3}, true, true),
                                         EspUnit(ConvSpec{kImageChannels, out, 1}, true, false)));
  act = register_module("act", prelu(out));
}

Tensor DownSamplerImpl::forward(const Tensor& x, const Tensor& image) {
  const Tensor out = torch::cat({halve(x), eesp(x)}, 1);
  TORCH_CHECK(image.size(2) == out.size(2) && image.size(3) == out.size(3), "ESPNetv2: the image pyramid is ",
              image.sizes(), " where the level is ", out.sizes(), " (input not a multiple of 16?)");
  return act(out + inp_reinf->forward(image));
}

EspEncoderImpl::EspEncoderImpl() {
  const int64_t* c = kLevelChannels;
  level1 = register_module("level1", EspUnit(ConvSpec{kImageChannels, c[0], 3, 2}, true, true));
  level2_0 = register_module("level2_0", DownSampler(c[0], c[1], kBranches, kReceptiveLimit[0]));
  level3_0 = register_module("level3_0", DownSampler(c[1], c[2], kBranches, kReceptiveLimit[1]));
  level3 = register_module("level3", torch::nn::ModuleList());
  for (int i = 0; i < kLevel3Units; ++i) level3->push_back(Eesp(c[2], c[2], 1, kBranches, kReceptiveLimit[2]));
  level4_0 = register_module("level4_0", DownSampler(c[2], c[3], kBranches, kReceptiveLimit[2]));
  level4 = register_module("level4", torch::nn::ModuleList());
  for (int i = 0; i < kLevel4Units; ++i) level4->push_back(Eesp(c[3], c[3], 1, kBranches, kReceptiveLimit[3]));
}

EncoderLevels EspEncoderImpl::forward(const Tensor& x) {
  // The reference pools the input image again from full size in every downsampler until it meets the
  // level's size; pooling it once per level gives the same tensors.
  const Tensor image2 = halve(x), image4 = halve(image2), image8 = halve(image4), image16 = halve(image8);
  EncoderLevels out;
  out.level1 = level1(x);
  out.level2 = level2_0(out.level1, image4);
  Tensor y = level3_0(out.level2, image8);
  for (const auto& unit : *level3) y = unit->as<Eesp>()->forward(y);
  out.level3 = y;
  y = level4_0(out.level3, image16);
  for (const auto& unit : *level4) y = unit->as<Eesp>()->forward(y);
  out.level4 = y;
  return out;
}

PyramidPoolImpl::PyramidPoolImpl(int64_t in, int64_t projected, int64_t out, bool last_layer) {
  const int64_t scales = std::size(kPyramidScales), merged = projected * scales;
  projection_layer = register_module("projection_layer", SeqUnit(ConvSpec{in, projected, 1}));
  stages = register_module("stages", torch::nn::ModuleList());
  for (int64_t i = 0; i < scales; ++i) stages->push_back(make_conv(ConvSpec{projected, projected, 3, 1, 1, projected}));
  merge_layer = register_module(
      "merge_layer",
      torch::nn::Sequential(SeqUnit(merged),  // one BatchNorm over all scales instead of one per scale
                            torch::nn::Functional(std::function<Tensor(Tensor)>([scales](Tensor x) { return shuffle_channels(x, scales); })),
                            SeqUnit(ConvSpec{merged, projected, 3, 1, 1, projected}),
                            make_conv(ConvSpec{projected, out, 1, 1, 1, 1, last_layer})));
  if (!last_layer) br = register_module("br", SeqUnit(out));
}

Tensor PyramidPoolImpl::forward(const Tensor& input) {
  const Tensor x = projection_layer(input);
  const int64_t h = x.size(2), w = x.size(3);
  std::vector<Tensor> pyramid;
  for (size_t i = 0; i < stages->size(); ++i) {
    const double s = kPyramidScales[i];
    // ceil of the product in double precision, as Python computes it (70 * 0.1 rounds up to 8).
    const int64_t hs = std::max<int64_t>(kPyramidMinSize, static_cast<int64_t>(std::ceil(h * s)));
    const int64_t ws = std::max<int64_t>(kPyramidMinSize, static_cast<int64_t>(std::ceil(w * s)));
    auto* stage = stages[i]->as<torch::nn::Conv2d>();
    if (s < 1.0)
      pyramid.push_back(
          resize_aligned(stage->forward(F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions({hs, ws}))), h, w));
    else if (s > 1.0)
      pyramid.push_back(
          F::adaptive_avg_pool2d(stage->forward(resize_aligned(x, hs, ws)), F::AdaptiveAvgPool2dFuncOptions({h, w})));
    else
      pyramid.push_back(stage->forward(x));
  }
  const Tensor out = merge_layer->forward(torch::cat(pyramid, 1));
  return br.is_empty() ? out : br(out);
}

GatedProjectionImpl::GatedProjectionImpl(int64_t in, int64_t out) {
  wt_layer = register_module("wt_layer", torch::nn::Sequential(torch::nn::AdaptiveAvgPool2d(1), make_conv(ConvSpec{in, out, 1}),
                                                               torch::nn::Sigmoid()));
  expansion_layer = register_module("expansion_layer", SeqUnit(ConvSpec{in, out, 3, 1, 1, std::gcd(in, out)}));
}

Tensor GatedProjectionImpl::forward(const Tensor& x) { return expansion_layer(x) * wt_layer->forward(x); }

EspNetV2Impl::EspNetV2Impl() {
  const int64_t* c = kLevelChannels;
  const int64_t* d = kDecoderChannels;
  const int64_t p = kPyramidChannels;
  auto bn_prelu = [](int64_t n) { return torch::nn::Sequential(torch::nn::BatchNorm2d(n), prelu(n)); };
  base_net = register_module("base_net", EspEncoder());
  bu_dec_l1 = register_module("bu_dec_l1", PyramidPool(c[3], p, d[0], false));
  bu_dec_l2 = register_module("bu_dec_l2", PyramidPool(d[0], p, d[1], false));
  bu_dec_l3 = register_module("bu_dec_l3", PyramidPool(d[1], p, d[2], false));
  bu_dec_l4 = register_module("bu_dec_l4", PyramidPool(d[2], p, kClasses, true));
  merge_enc_dec_l2 = register_module("merge_enc_dec_l2", GatedProjection(c[2], d[0]));
  merge_enc_dec_l3 = register_module("merge_enc_dec_l3", GatedProjection(c[1], d[1]));
  merge_enc_dec_l4 = register_module("merge_enc_dec_l4", GatedProjection(c[0], d[2]));
  bu_br_l2 = register_module("bu_br_l2", bn_prelu(d[0]));
  bu_br_l3 = register_module("bu_br_l3", bn_prelu(d[1]));
  bu_br_l4 = register_module("bu_br_l4", bn_prelu(d[2]));
}

Tensor EspNetV2Impl::normalise(const Tensor& rgb) {
  const auto options = rgb.options();
  const Tensor mean = torch::tensor({0.485, 0.456, 0.406}, options).view({1, 3, 1, 1});
  const Tensor std = torch::tensor({0.229, 0.224, 0.225}, options).view({1, 3, 1, 1});
  return (rgb - mean) / std;
}

Outputs EspNetV2Impl::forward(const Tensor& x) {
  Outputs out;
  out.levels = base_net(x);
  const EncoderLevels& e = out.levels;
  // Bottom-up: each decoder level doubles the resolution and adds the gated encoder level of that size.
  auto up = [](const Tensor& y) { return resize_aligned(y, 2 * y.size(2), 2 * y.size(3)); };
  Tensor y = bu_dec_l1(e.level4);
  y = bu_dec_l2(bu_br_l2->forward(merge_enc_dec_l2(e.level3) + up(y)));
  y = bu_dec_l3(bu_br_l3->forward(merge_enc_dec_l3(e.level2) + up(y)));
  y = bu_dec_l4(bu_br_l4->forward(merge_enc_dec_l4(e.level1) + up(y)));
  out.logits = resize_aligned(y, x.size(2), x.size(3));
  return out;
}

EspNetV2 load_espnetv2(const std::filesystem::path& path) {
  const SafetensorsFile file = SafetensorsFile::open(path);
  EspNetV2 net;
  std::vector<std::pair<std::string, Tensor>> targets;
  for (const auto& item : net->named_parameters()) targets.emplace_back(item.key(), item.value());
  for (const auto& item : net->named_buffers()) targets.emplace_back(item.key(), item.value());
  std::vector<std::pair<std::string, Shape>> expected;
  for (const auto& [name, tensor] : targets) expected.emplace_back(name, tensor.sizes().vec());
  check_tensor_set(file, expected);  // every key, no other, every shape: one error listing all that differ

  torch::NoGradGuard no_grad;
  for (auto& [name, target] : targets) {
    const TensorEntry& entry = file.at(name);
    Tensor value = torch::empty(target.sizes(), torch::kFloat);
    file.read_float(entry, value.data_ptr<float>());
    if (!torch::isfinite(value).all().item<bool>())
      throw file_error(file.path(), "tensor '" + name + "' holds NaN or infinite values");
    target.copy_(value);  // num_batches_tracked is int64: copy_ converts
  }
  net->eval();  // BatchNorm from its running statistics
  return net;
}

}  // namespace lfg::espnet
