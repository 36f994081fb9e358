// The whole pi3 / LFG network (see net.h): stage order, shapes and checkpoint I/O.
#include <malloc.h>

#include <cstdint>
#include <cstdio>
#include <optional>

#include "recon/error.h"
#include "recon/model/espnet_layout.h"
#include "recon/model/net.h"
#include "recon/model/safetensors.h"

namespace lfg::net {
using torch::indexing::None;
using torch::indexing::Slice;

Pi3NetImpl::Pi3NetImpl(const ModelConfig& c) : config_(c) {
  register_token = register_parameter("register_token", torch::zeros({1, 1, c.registers, c.decoder.dim}));
  if (c.frame_order_rows > 0)
    frame_order_embed = register_parameter("frame_order_embed", torch::zeros({1, c.frame_order_rows, 1, c.decoder.dim}));
  image_mean = register_buffer("image_mean", torch::tensor({0.485f, 0.456f, 0.406f}).view({1, 3, 1, 1}));
  image_std = register_buffer("image_std", torch::tensor({0.229f, 0.224f, 0.225f}).view({1, 3, 1, 1}));
  if (c.street_encoder()) {
    street_encoder = register_module("encoder", espnet::EspEncoder());
    const int64_t fold = c.patch / espnet::kEncoderStride;
    token_embed = register_module("token_embed", torch::nn::Linear(espnet::kLevelChannels[3] * fold * fold, c.decoder.dim));
    fine_skips = register_module("fine_skips", FineSkipProjection(c.fine_width));
  } else {
    encoder = register_module("encoder", DinoEncoder(c));
  }
  decoder = register_module("decoder", torch::nn::ModuleList());
  for (int i = 0; i < c.decoder.depth; ++i) decoder->push_back(Block(c.decoder, true, true, c.layernorm_eps, c.qk_norm_eps));
  if (c.autoregressive()) {
    autoregressive_transformer = register_module("autoregressive_transformer", ARTransformer(c));
    if (c.modality_decoder) modality_decoder = register_module("modality_decoder", TransformerDecoder(c, c.point_out));
  }
  const int64_t p = c.patch;
  const bool fine = c.street_encoder();
  point_decoder = register_module("point_decoder", TransformerDecoder(c, c.point_out));
  if (fine) point_fine = register_module("point_head", FineHead(c.point_out, c.fine_width, 3));
  else point_head = register_module("point_head", LinearPts3d(c.point_out, 3, p));
  conf_decoder = register_module("conf_decoder", TransformerDecoder(c, c.point_out));
  conf_head = register_module("conf_head", LinearPts3d(c.point_out, 1, p));
  camera_decoder = register_module("camera_decoder", TransformerDecoder(c, c.camera_out));
  camera_head = register_module("camera_head", CameraHead(c.camera_out));
  if (c.segmentation_classes > 0) {
    segmentation_decoder = register_module("segmentation_decoder", TransformerDecoder(c, c.point_out));
    if (fine) segmentation_fine = register_module("segmentation_head", FineHead(c.point_out, c.fine_width, c.segmentation_classes));
    else segmentation_head = register_module("segmentation_head", LinearPts3d(c.point_out, c.segmentation_classes, p));
  }
  if (c.motion_channels > 0) {
    motion_decoder = register_module("motion_decoder", TransformerDecoder(c, c.point_out));
    if (fine) motion_fine = register_module("motion_head", FineHead(c.point_out, c.fine_width, c.motion_channels));
    else motion_head = register_module("motion_head", LinearPts3d(c.point_out, c.motion_channels, p));
  }
}

void Pi3NetImpl::set_compute_dtype(torch::ScalarType dtype) {
  dtype_ = dtype;
  register_token.set_data(register_token.to(dtype));
  if (frame_order_embed.defined()) frame_order_embed.set_data(frame_order_embed.to(dtype));
  if (!encoder.is_empty()) encoder->to(dtype);  // a street encoder stays float32, as its heads do
  decoder->to(dtype);
  for (auto* m : {&point_decoder, &conf_decoder, &camera_decoder, &segmentation_decoder, &motion_decoder})
    if (!m->is_empty()) (*m)->to(dtype);
  if (!autoregressive_transformer.is_empty()) autoregressive_transformer->to(dtype);
}

void Pi3NetImpl::train(bool on) {
  torch::nn::Module::train(on);
  if (!street_encoder.is_empty()) street_encoder->eval();
}

bool Pi3NetImpl::encoder_learns() const {
  return !street_encoder.is_empty() && street_encoder->parameters().front().requires_grad();
}

Encoded Pi3NetImpl::encode(const Tensor& images, Trace* trace) {
  const int64_t b = images.size(0), n = images.size(1), h = images.size(3), w = images.size(4);
  const Tensor normalised = ((images - image_mean) / image_std).reshape({b * n, 3, h, w});
  Encoded e;
  if (!street_encoder.is_empty()) {
    espnet::EncoderLevels levels;
    {
      std::optional<torch::NoGradGuard> frozen;
      if (!encoder_learns()) frozen.emplace();
      levels = street_encoder(normalised);
    }
    // Each token is its patch's square of 1/16 cells, all their channels side by side.
    const Tensor cells = torch::pixel_unshuffle(levels.level4, config_.patch / espnet::kEncoderStride);
    e.tokens = token_embed(cells.flatten(2).transpose(1, 2)).to(dtype_);
    e.skips = fine_skips(levels);
  } else {
    e.tokens = encoder(normalised.to(dtype_), trace);
  }
  if (trace) (*trace)["encoder_patch_tokens"] = e.tokens;
  return e;
}

Tensor Pi3NetImpl::decode(const Tensor& patch_tokens, int64_t b, int64_t n, int64_t rows, int64_t cols, Trace* trace) {
  const int64_t c = config_.decoder.dim, regs = config_.registers;
  Tensor hidden = torch::cat({register_token.expand({b, n, regs, c}).reshape({b * n, regs, c}), patch_tokens}, 1);
  const int64_t t = hidden.size(1);
  if (frame_order_embed.defined()) {
    if (n > frame_order_embed.size(1))
      throw Error("this checkpoint knows the order of at most " + std::to_string(frame_order_embed.size(1)) +
                  " observed frames, not " + std::to_string(n));
    hidden = (hidden.view({b, n, t, c}) + frame_order_embed.narrow(1, 0, n)).view({b * n, t, c});
  }
  const Rope frame_rope = make_rope(config_.registers, rows, cols, config_.decoder.head_dim(), config_.rope_freq,
                                    register_token.options());  // the trunk's dtype, on its device
  const Rope global_rope = frame_rope.repeat(n);
  std::vector<Tensor> last_two;
  for (size_t i = 0; i < decoder->size(); ++i) {
    const bool global = i % 2 == 1;
    hidden = hidden.reshape(global ? std::vector<int64_t>{b, n * t, c} : std::vector<int64_t>{b * n, t, c});
    hidden = decoder[i]->as<Block>()->forward(hidden, global ? &global_rope : &frame_rope);
    const Tensor per_frame = hidden.reshape({b * n, t, c});
    if (trace) {
      char name[48];
      std::snprintf(name, sizeof name, "decoder_block_%02zu", i);
      (*trace)[name] = per_frame;
    }
    if (i + 2 >= decoder->size()) last_two.push_back(per_frame);
  }
  Tensor out = torch::cat(last_two, -1);
  if (trace) (*trace)["decoder_out"] = out;
  return out;
}

Tensor Pi3NetImpl::rollout(const Tensor& hidden, int64_t b, int64_t n, int64_t future, bool kv_cache, Trace* trace) {
  if (future <= 0) return hidden;
  if (autoregressive_transformer.is_empty())
    throw Error("this is a pi3 checkpoint without an AR transformer: it cannot predict future frames");
  const int64_t t = hidden.size(1), d = hidden.size(2);
  // One sequence over time per (batch, token position).
  const Tensor sequences = hidden.view({b, n, t, d}).permute({0, 2, 1, 3}).reshape({b * t, n, d});
  const Tensor generated = autoregressive_transformer->rollout(sequences, future, t, kv_cache);
  Tensor all = torch::cat({sequences, generated}, 1).view({b, t, n + future, d}).permute({0, 2, 1, 3}).reshape({b * (n + future), t, d});
  if (trace) (*trace)["ar_tokens"] = all;
  return all;
}

NetOutputs Pi3NetImpl::heads(const Tensor& hidden, int64_t b, int64_t f, int64_t h, int64_t w, const FineSkips& skips,
                             Trace* trace) {
  const int64_t p = config_.patch, rows = h / p, cols = w / p, regs = config_.registers;
  const Rope rope = make_rope(config_.registers, rows, cols, config_.head_decoder.head_dim(), config_.rope_freq,
                              register_token.options());
  auto run = [&](TransformerDecoder& dec, const char* name) {
    Tensor out = dec(hidden, rope);
    if (trace) (*trace)[name] = out;
    return out.index({Slice(), Slice(regs, None)}).to(torch::kFloat);  // heads run in fp32 without registers
  };
  NetOutputs o;
  {
    const Tensor tokens = run(point_decoder, "point_decoder_out");
    const Tensor raw = (point_fine.is_empty() ? point_head(tokens, rows, cols) : point_fine(tokens, rows, cols, skips, h, w))
                           .reshape({b, f, h, w, -1});
    const auto xy_z = raw.split_with_sizes({2, 1}, -1);
    const Tensor z = torch::exp(xy_z[1]);
    o.local_points = torch::cat({xy_z[0] * z, z}, -1);
  }
  o.conf = conf_head(run(conf_decoder, "conf_decoder_out"), rows, cols).reshape({b, f, h, w, -1});
  o.camera_poses = camera_head(run(camera_decoder, "camera_decoder_out"), rows, cols, trace).reshape({b, f, 4, 4});
  const Tensor homogeneous = torch::cat({o.local_points, torch::ones_like(o.local_points.narrow(-1, 0, 1))}, -1);
  o.points = torch::einsum("bnij,bnhwj->bnhwi", {o.camera_poses, homogeneous}).narrow(-1, 0, 3);
  auto dense = [&](TransformerDecoder& dec, LinearPts3d& patch_head, FineHead& fine_head, const char* name) {
    const Tensor tokens = run(dec, name);
    return (fine_head.is_empty() ? patch_head(tokens, rows, cols) : fine_head(tokens, rows, cols, skips, h, w))
        .reshape({b, f, h, w, -1});
  };
  if (!segmentation_decoder.is_empty())
    o.segmentation = dense(segmentation_decoder, segmentation_head, segmentation_fine, "segmentation_decoder_out");
  if (!motion_decoder.is_empty()) o.motion = dense(motion_decoder, motion_head, motion_fine, "motion_decoder_out");
  return o;
}

NetOutputs Pi3NetImpl::forward(const Tensor& images, int64_t future, bool kv_cache, Trace* trace) {
  TORCH_CHECK(images.dim() == 5 && images.size(2) == 3, "images must be [B, N, 3, H, W]");
  const int64_t b = images.size(0), n = images.size(1), h = images.size(3), w = images.size(4), p = config_.patch;
  TORCH_CHECK(h % p == 0 && w % p == 0, "image size must be a multiple of the patch size");
  const Encoded encoded = encode(images, trace);
  Tensor hidden = decode(encoded.tokens, b, n, h / p, w / p, trace);
  hidden = rollout(hidden, b, n, future, kv_cache, trace);
  const int64_t frames = n + std::max<int64_t>(future, 0);
  const FineSkips skips = encoded.skips.at16.defined() ? encoded.skips.extended(b, n, frames) : FineSkips{};
  return heads(hidden, b, frames, h, w, skips, trace);
}

NetOutputs in_float32(NetOutputs o) {
  for (Tensor* t : {&o.local_points, &o.conf, &o.camera_poses, &o.points, &o.segmentation, &o.motion})
    if (t->defined()) *t = t->to(torch::kFloat);
  return o;
}

namespace {

Pi3Net load_weights(const SafetensorsFile& file, const ModelConfig& config, ModelConfig* config_out) {
  Pi3Net net(config);
  torch::NoGradGuard no_grad;
  auto assign = [&](const std::string& name, Tensor& target) {
    const TensorEntry* e = file.find(name);
    if (!e) throw file_error(file.path(), "missing key " + name);  // expected_tensors and the modules disagree
    const std::vector<int64_t> shape(e->shape.begin(), e->shape.end());
    Tensor value;
    const bool aligned = reinterpret_cast<uintptr_t>(file.data(*e)) % alignof(float) == 0;
    if (e->dtype == TensorDtype::F32 && aligned) {
      auto keep = file.mapping();
      value = torch::from_blob(const_cast<uint8_t*>(file.data(*e)), shape, [keep](void*) {}, torch::kFloat);
    } else {
      value = torch::empty(shape, torch::kFloat);
      file.read_float(*e, value.data_ptr<float>());
    }
    if (value.sizes() != target.sizes())
      throw file_error(file.path(), "shape mismatch: " + name + " is " + shape_string(e->shape));
    // NaN or infinite weights would fail deep inside a forward pass (an SVD that cannot converge).
    if (!torch::isfinite(value).all().item<bool>())
      throw file_error(file.path(), "tensor '" + name + "' holds NaN or infinite values");
    if (value.dtype() == target.dtype()) target.set_data(value);
    else target.copy_(value);  // BatchNorm's int64 batch counter, stored as float32
  };
  for (auto& item : net->named_parameters()) assign(item.key(), item.value());
  for (auto& item : net->named_buffers()) assign(item.key(), item.value());
  // The freshly initialised parameters just replaced sit as free heap memory (3.8 GB at full size);
  // hand it back so it does not add to the mapped weights in the resident set.
  malloc_trim(0);
  if (config_out) *config_out = config;
  return net;
}

}  // namespace

std::string torch_message(const c10::Error& error) {
  const std::string what = error.what_without_backtrace();
  return what.substr(0, what.find('\n'));
}

Pi3Net load_net(const std::filesystem::path& path, ModelConfig* config_out) {
  const SafetensorsFile file = SafetensorsFile::open(path);
  const ModelConfig config = infer_model_config(file);
  check_tensor_set(file, expected_tensors(config));
  try {
    return load_weights(file, config, config_out);
  } catch (const c10::Error& e) {
    throw file_error(file.path(), "cannot build the network: " + torch_message(e));
  }
}

void save_net(Pi3Net& net, const std::filesystem::path& path) {
  SafetensorsWriter writer;
  torch::NoGradGuard no_grad;
  auto add = [&](const std::string& name, const Tensor& t) {
    const Tensor c = t.detach().to(torch::kCPU, torch::kFloat).contiguous();
    writer.add(name, Shape(c.sizes().begin(), c.sizes().end()), c.data_ptr<float>());
  };
  // In the modules' registration order (the reference state_dict order), parameters before buffers
  // within each module as the reference lists them.
  std::map<std::string, Tensor> buffers;
  for (const auto& item : net->named_buffers()) buffers[item.key()] = item.value();
  add("register_token", net->register_token);
  for (const auto& [name, t] : buffers) add(name, t);
  for (const auto& item : net->named_parameters())
    if (item.key() != "register_token") add(item.key(), item.value());
  writer.set_metadata("format", "pt");
  writer.set_metadata("config", net->config().to_json());
  writer.write(path);
}

}  // namespace lfg::net
