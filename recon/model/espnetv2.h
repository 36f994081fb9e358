#pragma once
// INTERNAL header: ESPNetv2 (Mehta et al., CVPR 2019), the segmentation variant at width s = 2.0, as
// LibTorch modules. It includes <torch/torch.h> (~18 s per translation unit), so only recon/model/*.cpp
// and the trainer may include it; the rest of the project uses recon/model/street_segmenter.h.
//
// Written from the paper and the structure of the authors' code (github sacmehta/EdgeNets,
// model/segmentation/espnetv2.py and nn_layers/): module and parameter names equal that state_dict's
// keys (base_net.level1 .. level4, bu_dec_l1..l4, merge_enc_dec_l2..l4, bu_br_l2..l4), so
// named_parameters() and named_buffers() map one to one onto espnetv2-s2.0-cityscapes.safetensors.
//
//   EspEncoder   base_net: the EESPNet encoder without its classification level 5.
//                levels(x): level1 (/2, 32 ch), level2 (/4, 128), level3 (/8, 256), level4 (/16, 512).
//   EspNetV2     encoder + bottom-up decoder: 20 Cityscapes logits at the input size.
// Inputs are ImageNet-normalised RGB [B, 3, H, W] with H, W multiples of 16 (four stride-2 levels
// whose input-reinforcement branch must meet the image pyramid at the same size).
#include <torch/torch.h>

#include <filesystem>
#include <vector>

namespace lfg::espnet {

using torch::Tensor;

inline constexpr int64_t kClasses = 20;  // Cityscapes trainIds 0..18 and the ignore class

// A convolution's shape; padding keeps the size at stride 1: (kernel - 1) / 2 * dilation.
struct ConvSpec {
  int64_t in = 0, out = 0, kernel = 1, stride = 1, dilation = 1, groups = 1;
  bool bias = false;
};
torch::nn::Conv2d make_conv(const ConvSpec& spec);

// nn_layers/espnet_utils.py's units: an optional convolution, an optional BatchNorm, an optional
// PReLU, registered as `conv`, `bn`, `act` (CBR, CB, BR and CDilated are its four combinations).
class EspUnitImpl : public torch::nn::Module {
 public:
  EspUnitImpl(const ConvSpec& conv, bool bn, bool act);
  explicit EspUnitImpl(int64_t channels);  // BR: BatchNorm and PReLU only
  Tensor forward(Tensor x);
  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
  torch::nn::PReLU act{nullptr};
};
TORCH_MODULE(EspUnit);

// nn_layers/cnn_utils.py's CBR and BR: the same layers inside one nn.Sequential named `cbr` or `br`
// (keys NAME.0, NAME.1, NAME.2).
class SeqUnitImpl : public torch::nn::Module {
 public:
  explicit SeqUnitImpl(const ConvSpec& conv);  // CBR, as `cbr`
  explicit SeqUnitImpl(int64_t channels);      // BR, as `br`
  Tensor forward(const Tensor& x) { return layers->forward(x); }
  torch::nn::Sequential layers{nullptr};
};
TORCH_MODULE(SeqUnit);

// Extremely efficient spatial pyramid: a grouped 1x1 reduction to nOut/k channels, k depth-wise 3x3
// branches of growing dilation added hierarchically (each to the previous: no gridding), BN+PReLU
// over their concatenation, a grouped 1x1 expansion; residual and PReLU at stride 1. At stride 2
// (inside a DownSampler) it returns the expansion alone; its module_act is then unused, as in the
// reference, and still loaded since the state_dict has it.
class EespImpl : public torch::nn::Module {
 public:
  EespImpl(int64_t in, int64_t out, int64_t stride, int64_t branches, int64_t receptive_limit);
  Tensor forward(const Tensor& x);
  EspUnit proj_1x1{nullptr}, conv_1x1_exp{nullptr}, br_after_cat{nullptr};
  torch::nn::ModuleList spp_dw;
  torch::nn::PReLU module_act{nullptr};
  int64_t stride;
};
TORCH_MODULE(Eesp);

// Halves the resolution: [3x3 average pool | stride-2 EESP] concatenated, plus the input image
// pooled to the same size through a small CBR + CB (input reinforcement), then PReLU.
class DownSamplerImpl : public torch::nn::Module {
 public:
  DownSamplerImpl(int64_t in, int64_t out, int64_t branches, int64_t receptive_limit);
  // image: the network input average-pooled to this level's output size.
  Tensor forward(const Tensor& x, const Tensor& image);
  Eesp eesp{nullptr};
  torch::nn::Sequential inp_reinf{nullptr};
  torch::nn::PReLU act{nullptr};
};
TORCH_MODULE(DownSampler);

struct EncoderLevels {
  Tensor level1, level2, level3, level4;  // /2, /4, /8, /16: 32, 128, 256, 512 channels at s = 2
};

class EspEncoderImpl : public torch::nn::Module {
 public:
  EspEncoderImpl();
  EncoderLevels forward(const Tensor& x);  // x normalised, [B, 3, H, W], H and W multiples of 16
  EspUnit level1{nullptr};
  DownSampler level2_0{nullptr}, level3_0{nullptr}, level4_0{nullptr};
  torch::nn::ModuleList level3, level4;
};
TORCH_MODULE(EspEncoder);

// Efficient pyramid pooling: project to few channels, a depth-wise 3x3 at five scales (2, 1.5, 1,
// 0.5, 0.1 of the map, each at least 5x5; resized bilinearly with corners aligned, pooled back
// adaptively), BN+PReLU, channel shuffle, grouped 3x3 CBR, 1x1 to the output (+ BN+PReLU but in the
// last layer, whose 1x1 has a bias instead).
class PyramidPoolImpl : public torch::nn::Module {
 public:
  PyramidPoolImpl(int64_t in, int64_t projected, int64_t out, bool last_layer);
  Tensor forward(const Tensor& x);
  SeqUnit projection_layer{nullptr}, br{nullptr};
  torch::nn::ModuleList stages;
  torch::nn::Sequential merge_layer{nullptr};
};
TORCH_MODULE(PyramidPool);

// An encoder level projected to the decoder's width: a grouped 3x3 CBR gated per channel by a sigmoid
// of the level's global average (nn_layers/efficient_pt.py's EfficientPWConv).
class GatedProjectionImpl : public torch::nn::Module {
 public:
  GatedProjectionImpl(int64_t in, int64_t out);
  Tensor forward(const Tensor& x);
  torch::nn::Sequential wt_layer{nullptr};
  SeqUnit expansion_layer{nullptr};
};
TORCH_MODULE(GatedProjection);

struct Outputs {
  EncoderLevels levels;
  Tensor logits;  // [B, 20, H, W]
};

class EspNetV2Impl : public torch::nn::Module {
 public:
  EspNetV2Impl();
  Outputs forward(const Tensor& x);  // x normalised
  // x: RGB in [0, 1]; ImageNet's mean and std applied here, as the authors' data loader does.
  static Tensor normalise(const Tensor& rgb);
  EspEncoder base_net{nullptr};
  PyramidPool bu_dec_l1{nullptr}, bu_dec_l2{nullptr}, bu_dec_l3{nullptr}, bu_dec_l4{nullptr};
  GatedProjection merge_enc_dec_l2{nullptr}, merge_enc_dec_l3{nullptr}, merge_enc_dec_l4{nullptr};
  torch::nn::Sequential bu_br_l2{nullptr}, bu_br_l3{nullptr}, bu_br_l4{nullptr};
};
TORCH_MODULE(EspNetV2);

// Reads the authors' state_dict strictly: every parameter and buffer from its key, every key of the
// file used, shapes checked; BatchNorm in eval mode. Throws one lfg::Error naming the file.
EspNetV2 load_espnetv2(const std::filesystem::path& path);

}  // namespace lfg::espnet
