#pragma once
// INTERNAL header: the pi3 / LFG network as LibTorch modules. It includes <torch/torch.h> (~18 s per
// translation unit), so only recon/model/*.cpp and the trainer (recon/train/) may include it; the
// rest of the project uses the torch-free recon/model/predictor.h.
//
// Parameter names equal the reference state_dict keys (github yyfz/Pi3 `Pi3`, and the LFG fork's
// `AutoregressivePi3`), so named_parameters()/named_buffers() map one to one onto a checkpoint.
//
// Entry points (all work with autograd when not under torch::NoGradGuard / InferenceMode):
//   Pi3Net net = load_net(path, &config);          // or Pi3Net(config) for fresh modules
//   NetOutputs out = net->forward(images, future);  // images [B,N,3,H,W] RGB in [0,1], H, W multiples of 14
// or stage by stage (what forward does):
//   encode(images) -> patch tokens [B·N,P,C]; decode(tokens,B,N,rows,cols) -> [B·N,T,2C] (T = 5 + P);
//   rollout(hidden,B,N,M) -> [B·(N+M),T,2C]; heads(hidden,B,N+M,H,W) -> NetOutputs.
//   save_net(net, config, path) writes a checkpoint that load_net reads back.
#include <torch/torch.h>

#include <filesystem>
#include <map>
#include <string>

#include "recon/model/device.h"
#include "recon/model/espnetv2.h"
#include "recon/model/fine_head.h"
#include "recon/model/model_config.h"

namespace lfg::net {

using torch::Tensor;

// Named intermediate tensors (the parity fixtures' names), recorded when a forward is given one.
using Trace = std::map<std::string, Tensor>;

// softmax(q·kᵀ + mask)·v for q [.., Lq, d] (already scaled), k, v [.., Lk, d], computed in chunks
// so that at most ~32 M scores exist at once (global attention over 6 frames at 294x518 would
// otherwise hold 1.4 GB). mask: optional additive [Lq, Lk].
Tensor chunked_attention(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask = {});

// RoPE-2D cos/sin tables, one row per token of a frame: registers at (0,0), patch (r,c) at (r+1,c+1).
// Channels [0,d/2) rotate with the row, [d/2,d) with the column; within each half channel i pairs
// with i + d/4 (rotate-half); ω_i = freq^(−4i/d).
struct Rope {
  Tensor cos, sin;  // [L, head_dim]
  Rope repeat(int64_t frames) const;  // for global attention over frames (frame-major)
  Tensor apply(const Tensor& x) const;  // x [B, H, L, head_dim]
};
// Computed in float32 on the CPU (as the reference does), returned in `options`' dtype and device.
Rope make_rope(int registers, int rows, int cols, int head_dim, double freq, const torch::TensorOptions& options);

class LayerScaleImpl : public torch::nn::Module {
 public:
  explicit LayerScaleImpl(int64_t dim);
  Tensor forward(const Tensor& x) { return x * gamma; }
  Tensor gamma;
};
TORCH_MODULE(LayerScale);

class MlpImpl : public torch::nn::Module {  // fc1 -> exact GELU -> fc2
 public:
  MlpImpl(int64_t dim, int64_t hidden);
  Tensor forward(const Tensor& x);
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(Mlp);

class AttentionImpl : public torch::nn::Module {  // qkv, [q_norm, k_norm], proj
 public:
  AttentionImpl(const TransformerDims& dims, bool qk_norm, double qk_eps);
  Tensor forward(const Tensor& x, const Rope* rope = nullptr);
  int64_t heads;
  torch::nn::Linear qkv{nullptr}, proj{nullptr};
  torch::nn::LayerNorm q_norm{nullptr}, k_norm{nullptr};
};
TORCH_MODULE(Attention);

// Pre-norm transformer block: x += ls1(attn(norm1 x)); x += ls2(mlp(norm2 x)).
class BlockImpl : public torch::nn::Module {
 public:
  BlockImpl(const TransformerDims& dims, bool qk_norm, bool layer_scale, double eps, double qk_eps);
  Tensor forward(const Tensor& x, const Rope* rope = nullptr);
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  Attention attn{nullptr};
  Mlp mlp{nullptr};
  LayerScale ls1{nullptr}, ls2{nullptr};
};
TORCH_MODULE(Block);

// DINOv2 with registers: patch embed, cls + resized pos-embed, DINO registers, blocks, final norm.
class DinoEncoderImpl : public torch::nn::Module {
 public:
  explicit DinoEncoderImpl(const ModelConfig& config);
  // x [B·N,3,H,W] normalised; returns the normed patch tokens [B·N, P, C].
  Tensor forward(const Tensor& x, Trace* trace = nullptr);
  // The pos-embed for an input of rows x cols patches: [1, 1 + rows·cols, C] (bicubic, antialiased).
  Tensor resized_pos_embed(int64_t rows, int64_t cols) const;
  Tensor cls_token, pos_embed, register_tokens;
  torch::nn::Conv2d proj{nullptr};  // registered as patch_embed.proj
  torch::nn::ModuleList blocks;
  torch::nn::LayerNorm norm{nullptr};
  int64_t grid;
};
TORCH_MODULE(DinoEncoder);

// projects (2C -> D), frame-wise RoPE blocks, linear_out.
class TransformerDecoderImpl : public torch::nn::Module {
 public:
  TransformerDecoderImpl(const ModelConfig& config, int64_t out_dim);
  Tensor forward(const Tensor& x, const Rope& rope);
  torch::nn::Linear projects{nullptr}, linear_out{nullptr};
  torch::nn::ModuleList blocks;
};
TORCH_MODULE(TransformerDecoder);

// Per patch token: Linear to C·p² values, pixel-shuffled into its own p x p patch -> [B, H, W, C].
class LinearPts3dImpl : public torch::nn::Module {
 public:
  LinearPts3dImpl(int64_t in_dim, int64_t channels, int64_t patch);
  Tensor forward(const Tensor& tokens, int64_t rows, int64_t cols);
  torch::nn::Linear proj{nullptr};
  int64_t patch;
};
TORCH_MODULE(LinearPts3d);

class ResConvBlockImpl : public torch::nn::Module {
 public:
  explicit ResConvBlockImpl(int64_t dim);
  Tensor forward(const Tensor& x);
  torch::nn::Linear res_conv1{nullptr}, res_conv2{nullptr}, res_conv3{nullptr};
};
TORCH_MODULE(ResConvBlock);

// Residual MLPs, mean over patches, MLP, fc_t / fc_rot; rotation by the SVD rule. Runs in fp32.
class CameraHeadImpl : public torch::nn::Module {
 public:
  explicit CameraHeadImpl(int64_t dim);
  Tensor forward(const Tensor& tokens, int64_t rows, int64_t cols, Trace* trace = nullptr);  // -> [B, 4, 4]
  torch::nn::ModuleList res_conv;
  torch::nn::Sequential more_mlps{nullptr};
  torch::nn::Linear fc_t{nullptr}, fc_rot{nullptr};
};
TORCH_MODULE(CameraHead);
// Nearest rotation to each row-normalised 3x3 (m [B, 9] row-major), reflection fixed.
Tensor svd_rotation(const Tensor& m);

// LFG: causal attention over time at each token position, learnable temporal + spatial encoding.
struct ARCache {  // keys/values per block for the frames processed so far
  std::vector<Tensor> k, v;
  int64_t frames = 0;
};

class ARBlockImpl : public torch::nn::Module {
 public:
  ARBlockImpl(const TransformerDims& dims, double eps);
  // x [S, L, D]; attends causally to the cached frames and to itself; appends its K/V to k_cache/v_cache.
  Tensor forward(const Tensor& x, Tensor& k_cache, Tensor& v_cache);
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  torch::nn::Linear qkv{nullptr}, out_proj{nullptr};  // registered as attn.qkv / attn.out_proj
  torch::nn::Sequential mlp{nullptr};                 // 0 Linear, 1 GELU, 2 Dropout, 3 Linear, 4 Dropout
  int64_t heads;
};
TORCH_MODULE(ARBlock);

class ARTransformerImpl : public torch::nn::Module {
 public:
  explicit ARTransformerImpl(const ModelConfig& config);
  // x [S, L, D] raw tokens of frames cache.frames .. cache.frames+L-1, S = B·T sequences (position
  // s = row mod T); returns the final-normed outputs [S, L, D] and extends the cache.
  Tensor forward(const Tensor& x, int64_t tokens_per_frame, ARCache& cache);
  // Rolls out `future` frames from observed [S, N, D]; returns the generated tokens [S, M, D].
  // kv_cache false recomputes the whole sequence each step, as the reference does.
  Tensor rollout(const Tensor& observed, int64_t future, int64_t tokens_per_frame, bool kv_cache = true);
  Tensor temporal_embed, spatial_embed, temporal_scale, spatial_scale;  // temporal_pos_embed.*
  torch::nn::ModuleList blocks;
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(ARTransformer);

// Outputs as the reference returns them: [B, F, ...]; conf, segmentation, motion are raw logits.
struct NetOutputs {
  Tensor local_points, conf, camera_poses, points, segmentation, motion;
};
// The outputs in float32 (what autocast made bfloat16 comes back; float32 ones are returned as they are).
NetOutputs in_float32(NetOutputs outputs);

// What the image encoder gives the decoder: patch tokens [B·N, P, C], and on a street student the
// encoder levels for the fine heads (undefined tensors otherwise).
struct Encoded {
  Tensor tokens;
  FineSkips skips;
};

class Pi3NetImpl : public torch::nn::Module {
 public:
  explicit Pi3NetImpl(const ModelConfig& config);
  NetOutputs forward(const Tensor& images, int64_t future, bool kv_cache = true, Trace* trace = nullptr);
  Encoded encode(const Tensor& images, Trace* trace = nullptr);
  Tensor decode(const Tensor& patch_tokens, int64_t batch, int64_t frames, int64_t rows, int64_t cols,
                Trace* trace = nullptr);
  Tensor rollout(const Tensor& hidden, int64_t batch, int64_t frames, int64_t future, bool kv_cache = true,
                 Trace* trace = nullptr);
  // skips: the encoder levels of all `frames` frames (FineSkips::extended); street students only.
  NetOutputs heads(const Tensor& hidden, int64_t batch, int64_t frames, int64_t height, int64_t width,
                   const FineSkips& skips = {}, Trace* trace = nullptr);
  // BatchNorm in a street student's ESPNetv2 encoder always uses the running statistics its authors
  // trained on Cityscapes: a batch of 2 clips x 3 frames cannot estimate them.
  void train(bool on = true) override;
  // Whether the street encoder learns (TrainConfig::freeze_encoder off); frozen, it runs without autograd.
  bool encoder_learns() const;
  // Runs the transformer trunk (encoder, decoders, AR) in `dtype` (kBFloat16 for speed) while the
  // dense and camera heads stay float32.
  void set_compute_dtype(torch::ScalarType dtype);
  const ModelConfig& config() const { return config_; }

  Tensor register_token, frame_order_embed, image_mean, image_std;  // frame_order_embed: see ModelConfig
  DinoEncoder encoder{nullptr};
  // A street student's encoder and its additions, registered as "encoder", "token_embed",
  // "fine_skips" and "point_head" / "segmentation_head" / "motion_head" (see ModelConfig::ImageEncoder).
  espnet::EspEncoder street_encoder{nullptr};
  torch::nn::Linear token_embed{nullptr};
  FineSkipProjection fine_skips{nullptr};
  FineHead point_fine{nullptr}, segmentation_fine{nullptr}, motion_fine{nullptr};
  torch::nn::ModuleList decoder;
  ARTransformer autoregressive_transformer{nullptr};
  TransformerDecoder point_decoder{nullptr}, conf_decoder{nullptr}, camera_decoder{nullptr},
      segmentation_decoder{nullptr}, motion_decoder{nullptr}, modality_decoder{nullptr};
  LinearPts3d point_head{nullptr}, conf_head{nullptr}, segmentation_head{nullptr}, motion_head{nullptr};
  CameraHead camera_head{nullptr};

 private:
  ModelConfig config_;
  torch::ScalarType dtype_ = torch::kFloat;
};
TORCH_MODULE(Pi3Net);

// Reads the architecture and weights (strictly: every key, every shape) from a safetensors file.
// F32 tensors are zero-copy views of the private mapping; F16/BF16 are converted to float32.
Pi3Net load_net(const std::filesystem::path& path, ModelConfig* config_out = nullptr);
// LibTorch's message without its backtrace, cut to its first line: what a user is shown when a
// LibTorch call fails on their input (rethrown as lfg::Error naming the file).
std::string torch_message(const c10::Error& error);
// The torch device of `device`; CUDA GPU `index` (distributed training: LOCAL_RANK's), -1 = the current one.
torch::Device torch_device(Device device, int index = -1);

// bfloat16 autocast on CUDA for its scope (the trainer's forward pass over float32 weights); nothing
// on the CPU, where training stays float32. Restores the previous state on exit.
class CudaAutocast {
 public:
  explicit CudaAutocast(const torch::Device& device);
  ~CudaAutocast();
  CudaAutocast(const CudaAutocast&) = delete;
  CudaAutocast& operator=(const CudaAutocast&) = delete;

 private:
  bool active_ = false, previous_ = false;
};

// Copies the authors' ESPNetv2 encoder (base_net.* of `teacher`, espnetv2-s2.0-cityscapes.safetensors)
// into a street student's "encoder", every tensor checked by name and shape. Throws lfg::Error naming
// the file.
void transplant_street_encoder(Pi3Net& net, const std::filesystem::path& teacher);

// Writes every parameter and buffer (float32, from any device) with the config in __metadata__.
void save_net(Pi3Net& net, const std::filesystem::path& path);

}  // namespace lfg::net
