#include "recon/model/model_config.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "recon/error.h"
#include "recon/model/espnet_layout.h"

namespace lfg {
namespace {

using Tensors = std::vector<std::pair<std::string, Shape>>;

int64_t dim(const SafetensorsFile& f, const std::string& name, size_t axis) {
  const auto& e = f.at(name);
  if (axis >= e.shape.size())
    throw file_error(f.path(), "tensor '" + name + "' has shape " + shape_string(e.shape) + ", expected at least " +
                                   std::to_string(axis + 1) + " dimensions");
  return e.shape[axis];
}

// Number of consecutive indices i for which PREFIX{i}SUFFIX exists.
int count_indexed(const SafetensorsFile& f, const std::string& prefix, const std::string& suffix) {
  int n = 0;
  while (f.find(prefix + std::to_string(n) + suffix)) ++n;
  return n;
}

// Largest width, depth or count any config may have: far above the full-size model (1024 wide, 36
// deep), far below sizes whose products overflow.
constexpr int kMaxSize = 1 << 16;

int heads_from(const nlohmann::json& cfg, const char* key, int dim, int default_head_dim) {
  if (cfg.contains(key) && cfg[key].is_number_integer()) {
    const int64_t v = cfg[key].get<int64_t>();
    return v < 0 || v > kMaxSize ? -1 : static_cast<int>(v);  // out of range: refused by model_config_problem
  }
  return std::max(1, dim / default_head_dim);
}

// A tensor dimension as a config size; beyond int range it is reported as -1 (an invalid size).
int size_of(int64_t v) { return v < 0 || v > kMaxSize ? -1 : static_cast<int>(v); }

std::string dims_problem(const TransformerDims& d, const std::string& name) {
  if (d.dim <= 0 || d.depth <= 0 || d.heads <= 0 || d.mlp <= 0 || d.dim > kMaxSize || d.depth > kMaxSize ||
      d.heads > kMaxSize || d.mlp > kMaxSize)
    return name + " needs a width, depth, head count and MLP width in 1.." + std::to_string(kMaxSize) + " (has " +
           std::to_string(d.dim) + ", " + std::to_string(d.depth) + ", " + std::to_string(d.heads) + ", " +
           std::to_string(d.mlp) + ")";
  if (d.dim % d.heads) return name + " width " + std::to_string(d.dim) + " is not divisible by its " + std::to_string(d.heads) + " heads";
  return "";
}

void add_linear(Tensors& t, const std::string& name, int64_t out, int64_t in, bool bias = true) {
  t.push_back({name + ".weight", {out, in}});
  if (bias) t.push_back({name + ".bias", {out}});
}

void add_norm(Tensors& t, const std::string& name, int64_t width) {
  t.push_back({name + ".weight", {width}});
  t.push_back({name + ".bias", {width}});
}

// A pre-norm block in the reference's attribute order.
void add_block(Tensors& t, const std::string& p, const TransformerDims& d, bool qk_norm, bool layer_scale) {
  add_norm(t, p + "norm1", d.dim);
  add_linear(t, p + "attn.qkv", 3 * d.dim, d.dim);
  add_linear(t, p + "attn.proj", d.dim, d.dim);
  if (qk_norm) {
    add_norm(t, p + "attn.q_norm", d.head_dim());
    add_norm(t, p + "attn.k_norm", d.head_dim());
  }
  if (layer_scale) t.push_back({p + "ls1.gamma", {d.dim}});
  add_norm(t, p + "norm2", d.dim);
  add_linear(t, p + "mlp.fc1", d.mlp, d.dim);
  add_linear(t, p + "mlp.fc2", d.dim, d.mlp);
  if (layer_scale) t.push_back({p + "ls2.gamma", {d.dim}});
}

void add_conv(Tensors& t, const std::string& name, int64_t out, int64_t in, int64_t kernel) {
  t.push_back({name + ".weight", {out, in, kernel, kernel}});
  t.push_back({name + ".bias", {out}});
}

// recon/model/fine_head.h: the token features to fine_width channels, refined at 1/16, 1/8 (width w)
// and 1/4 (width w / 2) with the encoder's levels added, then a 1x1 to the output channels.
void add_fine_head(Tensors& t, const std::string& name, const ModelConfig& c, int64_t out) {
  const int64_t w = c.fine_width, half = w / 2;
  add_linear(t, name + ".proj", w, c.point_out);
  add_conv(t, name + ".refine16", w, w, 3);
  add_conv(t, name + ".refine8", w, w, 3);
  add_conv(t, name + ".narrow", half, w, 1);
  add_conv(t, name + ".refine4", half, half, 3);
  add_conv(t, name + ".out", out, half, 1);
}

void add_head_decoder(Tensors& t, const std::string& name, const ModelConfig& c, int out) {
  add_linear(t, name + ".projects", c.head_decoder.dim, 2 * c.decoder.dim);
  for (int i = 0; i < c.head_decoder.depth; ++i)
    add_block(t, name + ".blocks." + std::to_string(i) + ".", c.head_decoder, false, false);
  add_linear(t, name + ".linear_out", out, c.head_decoder.dim);
}

}  // namespace

std::string ModelConfig::summary() const {
  const std::string eyes = street_encoder() ? "ESPNetv2 encoder (patch " + std::to_string(patch) + ")"
                                           : "encoder " + std::to_string(encoder.dim) + "x" + std::to_string(encoder.depth);
  std::string s = kind() + ": " + eyes + ", decoder " + std::to_string(decoder.dim) + "x" + std::to_string(decoder.depth) + ", head decoders " +
                  std::to_string(head_decoder.dim) + "x" + std::to_string(head_decoder.depth);
  if (autoregressive())
    s += ", AR " + std::to_string(ar.dim) + "x" + std::to_string(ar.depth) + " (default " +
         std::to_string(future_frames) + " future frames)";
  else
    s += ", no AR transformer (0 future frames)";
  s += segmentation_classes ? ", segmentation " + std::to_string(segmentation_classes) + " classes" : ", no segmentation";
  s += motion_channels ? ", motion" : ", no motion";
  const double millions = static_cast<double>(parameter_count()) / 1e6;
  char buf[48];
  std::snprintf(buf, sizeof buf, "; %.1f M parameters", millions);
  return s + buf;
}

std::string ModelConfig::to_json() const {
  nlohmann::ordered_json j{{"patch_size", patch}};
  if (street_encoder()) {
    j["image_encoder"] = "espnetv2";
    j["fine_width"] = fine_width;
  } else {
    j["enc_img_size"] = pos_grid * patch;
    j["enc_embed_dim"] = encoder.dim;
    j["enc_depth"] = encoder.depth;
    j["enc_num_heads"] = encoder.heads;
    j["enc_mlp_ratio"] = encoder.dim ? double(encoder.mlp) / encoder.dim : 0.0;
    j["enc_num_register_tokens"] = encoder_registers;
  }
  const nlohmann::ordered_json rest{{"dec_embed_dim", decoder.dim},
                           {"dec_depth", decoder.depth},
                           {"dec_num_heads", decoder.heads},
                           {"dec_mlp_ratio", decoder.dim ? double(decoder.mlp) / decoder.dim : 0.0},
                           {"num_register_tokens", registers},
                           {"head_dec_embed_dim", head_decoder.dim},
                           {"head_dec_depth", head_decoder.depth},
                           {"head_dec_num_heads", head_decoder.heads},
                           {"head_dec_mlp_ratio", head_decoder.dim ? double(head_decoder.mlp) / head_decoder.dim : 0.0},
                           {"point_dec_out_dim", point_out},
                           {"camera_dec_out_dim", camera_out},
                           {"rope_freq", rope_freq},
                           {"layernorm_eps", layernorm_eps},
                           {"qk_norm_eps", qk_norm_eps}};
  j.update(rest);
  if (autoregressive()) {
    j["n_future_frames"] = future_frames;
    j["ar_n_layers"] = ar.depth;
    j["ar_n_heads"] = ar.heads;
    j["ar_d_ff"] = ar.mlp;
    j["ar_max_seq_len"] = ar_max_frames;
    j["ar_max_spatial_len"] = ar_spatial_rows;
    j["ar_layernorm_eps"] = ar_layernorm_eps;
    j["has_modality_decoder"] = modality_decoder;
  }
  if (frame_order_rows > 0) j["frame_order_embedding"] = frame_order_rows;  // pi3 and LFG have none
  if (input_width > 0 && input_height > 0) {
    j["input_width"] = input_width;
    j["input_height"] = input_height;
  }
  j["segmentation_num_classes"] = segmentation_classes;
  j["motion_channels"] = motion_channels;
  return j.dump();
}

int64_t ModelConfig::parameter_count() const {
  int64_t n = 0;
  for (const auto& [name, shape] : expected_tensors(*this)) n += shape_count(shape);
  return n;
}

ModelConfig ModelConfig::pi3_full() {
  ModelConfig c;
  c.encoder = {1024, 24, 16, 4096};
  c.decoder = {1024, 36, 16, 4096};
  c.head_decoder = {1024, 5, 16, 4096};
  c.point_out = 1024;
  c.camera_out = 512;
  return c;
}

ModelConfig infer_model_config(const SafetensorsFile& f) {
  nlohmann::json cfg = nlohmann::json::object();
  if (auto it = f.metadata().find("config"); it != f.metadata().end()) {
    cfg = nlohmann::json::parse(it->second, nullptr, false);
    if (cfg.is_discarded() || !cfg.is_object()) throw file_error(f.path(), "__metadata__ config is not a JSON object");
  }
  auto number = [&](const char* key, double fallback) {
    return cfg.contains(key) && cfg[key].is_number() ? cfg[key].get<double>() : fallback;
  };
  // A whole number from the config; anything else (2.5, 1e300, -7) becomes -1 for the checks to refuse.
  auto count = [&](const char* key, int fallback) {
    const double v = number(key, fallback);
    return v >= 0 && v <= kMaxSize && v == std::floor(v) ? static_cast<int>(v) : -1;
  };

  ModelConfig c;
  const std::string fc1 = ".mlp.fc1.weight";
  if (f.find("encoder.level1.conv.weight")) {
    // The street student: the patch from the token embedding's input, 512 channels of each 1/16
    // cell of a patch x patch square.
    c.image_encoder = ModelConfig::ImageEncoder::EspNetV2;
    const int64_t cells = dim(f, "token_embed.weight", 1) / espnet::kLevelChannels[3];
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(std::max<int64_t>(cells, 0)))));
    if (side < 1 || static_cast<int64_t>(side) * side * espnet::kLevelChannels[3] != dim(f, "token_embed.weight", 1))
      throw file_error(f.path(), "token_embed.weight does not fold a square of 1/16 cells of 512 channels");
    c.patch = side * static_cast<int>(espnet::kEncoderStride);
    c.pos_grid = 1;
    c.encoder_registers = 0;
    c.fine_width = size_of(dim(f, "point_head.proj.weight", 0));
  } else {
    c.encoder.dim = size_of(dim(f, "encoder.patch_embed.proj.weight", 0));
    c.patch = size_of(dim(f, "encoder.patch_embed.proj.weight", 2));
    const int64_t pos_rows = dim(f, "encoder.pos_embed", 1) - 1;
    if (pos_rows < 1 || pos_rows > kMaxSize * int64_t(kMaxSize))
      throw file_error(f.path(), "encoder.pos_embed has " + std::to_string(pos_rows) + " grid rows");
    c.pos_grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(pos_rows))));
    if (static_cast<int64_t>(c.pos_grid) * c.pos_grid != pos_rows)
      throw file_error(f.path(), "encoder.pos_embed has " + std::to_string(pos_rows) + " grid rows, not a square grid");
    c.encoder_registers = f.find("encoder.register_tokens") ? size_of(dim(f, "encoder.register_tokens", 1)) : 0;
    c.encoder.depth = count_indexed(f, "encoder.blocks.", ".norm1.weight");
    c.encoder.mlp = size_of(dim(f, "encoder.blocks.0" + fc1, 0));
    c.encoder.heads = heads_from(cfg, "enc_num_heads", c.encoder.dim, 64);
  }

  c.decoder.dim = size_of(dim(f, "decoder.0.norm1.weight", 0));
  c.decoder.depth = count_indexed(f, "decoder.", ".norm1.weight");
  c.decoder.mlp = size_of(dim(f, "decoder.0" + fc1, 0));
  const int qk_width = size_of(dim(f, "decoder.0.attn.q_norm.weight", 0));
  c.decoder.heads = heads_from(cfg, "dec_num_heads", c.decoder.dim, std::max(1, qk_width));
  c.registers = size_of(dim(f, "register_token", 2));
  c.frame_order_rows = f.find("frame_order_embed") ? size_of(dim(f, "frame_order_embed", 1)) : 0;

  c.head_decoder.dim = size_of(dim(f, "point_decoder.projects.weight", 0));
  c.head_decoder.depth = count_indexed(f, "point_decoder.blocks.", ".norm1.weight");
  c.head_decoder.mlp = size_of(dim(f, "point_decoder.blocks.0" + fc1, 0));
  c.head_decoder.heads = heads_from(cfg, "head_dec_num_heads", c.head_decoder.dim, 64);
  c.point_out = size_of(dim(f, "point_decoder.linear_out.weight", 0));
  c.camera_out = size_of(dim(f, "camera_decoder.linear_out.weight", 0));

  c.rope_freq = number("rope_freq", c.rope_freq);
  c.layernorm_eps = number("layernorm_eps", c.layernorm_eps);
  c.qk_norm_eps = number("qk_norm_eps", c.qk_norm_eps);

  const std::string ar = "autoregressive_transformer.";
  if (f.find(ar + "norm.weight")) {
    c.ar.dim = size_of(dim(f, ar + "norm.weight", 0));
    c.ar.depth = count_indexed(f, ar + "blocks.", ".norm1.weight");
    c.ar.mlp = size_of(dim(f, ar + "blocks.0.mlp.0.weight", 0));
    c.ar.heads = heads_from(cfg, "ar_n_heads", c.ar.dim, 256);
    c.ar_max_frames = size_of(dim(f, ar + "temporal_pos_embed.temporal_embed", 0));
    c.ar_spatial_rows = size_of(dim(f, ar + "temporal_pos_embed.spatial_embed", 0));
    c.ar_layernorm_eps = number("ar_layernorm_eps", c.ar_layernorm_eps);
    c.future_frames = count("n_future_frames", 3);
  }
  if (c.street_encoder()) {  // fine heads: one output channel per class of their last 1x1
    if (f.find("segmentation_head.out.weight"))
      c.segmentation_classes = size_of(dim(f, "segmentation_head.out.weight", 0));
    if (f.find("motion_head.out.weight")) c.motion_channels = size_of(dim(f, "motion_head.out.weight", 0));
  } else {
    const int64_t patch_area = std::max<int64_t>(1, static_cast<int64_t>(c.patch) * c.patch);  // 0: refused below
    if (f.find("segmentation_head.proj.weight"))
      c.segmentation_classes = size_of(dim(f, "segmentation_head.proj.weight", 0) / patch_area);
    if (f.find("motion_head.proj.weight"))
      c.motion_channels = size_of(dim(f, "motion_head.proj.weight", 0) / patch_area);
  }
  c.modality_decoder = f.find("modality_decoder.projects.weight") != nullptr;
  c.input_width = count("input_width", 0);
  c.input_height = count("input_height", 0);

  if (const std::string problem = model_config_problem(c); !problem.empty())
    throw file_error(f.path(), "inconsistent architecture: " + problem);
  return c;
}

std::string model_config_problem(const ModelConfig& c) {
  auto in_range = [](int v, int lo, int hi) { return v >= lo && v <= hi; };
  auto positive_finite = [](double v) { return std::isfinite(v) && v > 0; };
  if (!in_range(c.patch, 1, 1024)) return "patch size " + std::to_string(c.patch) + " is not in 1..1024";
  if (!in_range(c.pos_grid, 1, 4096)) return "position grid side " + std::to_string(c.pos_grid) + " is not in 1..4096";
  for (const auto& [d, name] : {std::pair{&c.decoder, "decoder"}, {&c.head_decoder, "head decoder"}})
    if (std::string p = dims_problem(*d, name); !p.empty()) return p;
  if (c.decoder.depth < 2) return "the decoder needs at least 2 blocks (frame and global)";
  if (c.street_encoder()) {
    if (c.patch % espnet::kEncoderStride)
      return "an ESPNetv2 student's patch " + std::to_string(c.patch) + " is not a multiple of 16";
    if (!in_range(c.fine_width, 2, 1024) || c.fine_width % 2)
      return "fine head width " + std::to_string(c.fine_width) + " is not an even number in 2..1024";
  } else {
    if (std::string p = dims_problem(c.encoder, "encoder"); !p.empty()) return p;
    if (c.encoder.dim != c.decoder.dim)
      return "encoder width " + std::to_string(c.encoder.dim) + " differs from decoder width " + std::to_string(c.decoder.dim);
  }
  if (c.decoder.head_dim() % 4 || c.head_decoder.head_dim() % 4) return "RoPE-2D needs head dims divisible by 4";
  if (!in_range(c.encoder_registers, 0, kMaxSize) || !in_range(c.registers, 0, kMaxSize))
    return "register token counts must be in 0.." + std::to_string(kMaxSize);
  if (!in_range(c.frame_order_rows, 0, 4096)) return "the frame-order table must have 0..4096 rows";
  if (!in_range(c.point_out, 1, kMaxSize) || !in_range(c.camera_out, 1, kMaxSize))
    return "point and camera decoder output widths must be in 1.." + std::to_string(kMaxSize);
  if (!positive_finite(c.rope_freq) || !positive_finite(c.layernorm_eps) || !positive_finite(c.qk_norm_eps) ||
      !positive_finite(c.ar_layernorm_eps))
    return "rope_freq and the eps values must be positive finite numbers";
  if (c.autoregressive()) {
    if (std::string p = dims_problem(c.ar, "AR transformer"); !p.empty()) return p;
    if (c.ar.dim != 2 * c.decoder.dim)
      return "AR width " + std::to_string(c.ar.dim) + " is not twice the decoder width";
    if (!in_range(c.ar_max_frames, 1, 4096) || !in_range(c.ar_spatial_rows, 1, kMaxSize))
      return "the AR position tables must have 1..4096 frames and 1.." + std::to_string(kMaxSize) + " rows";
    if (!in_range(c.future_frames, 0, c.ar_max_frames))
      return "default future frames " + std::to_string(c.future_frames) + " is not in 0.." + std::to_string(c.ar_max_frames);
  }
  if (!in_range(c.segmentation_classes, 0, 1024) || !in_range(c.motion_channels, 0, 16))
    return "segmentation classes must be in 0..1024 and motion channels in 0..16";
  const bool no_size = c.input_width == 0 && c.input_height == 0;
  if (!no_size && (!in_range(c.input_width, 1, 16384) || !in_range(c.input_height, 1, 16384) ||
                   c.input_width % c.patch || c.input_height % c.patch))
    return "input size " + std::to_string(c.input_width) + "x" + std::to_string(c.input_height) +
           " is not a multiple of the patch size " + std::to_string(c.patch) + " up to 16384";
  return "";
}

double estimate_forward_macs(const ModelConfig& c, int observed, int future, int width, int height, bool kv_cache) {
  const double p = static_cast<double>(width / c.patch) * (height / c.patch);
  const double n = observed, m = c.autoregressive() ? future : 0, frames = n + m;
  auto linears = [](double tokens, const TransformerDims& d) {
    return tokens * (4.0 * d.dim * d.dim + 2.0 * d.dim * d.mlp);
  };
  const double te = 1 + c.encoder_registers + p;
  // The ESPNetv2 encoder of a street student is not counted (a convolutional net of its own).
  double macs = c.street_encoder() ? 0.0
                                   : n * (p * c.encoder.dim * 3.0 * c.patch * c.patch +
                                          c.encoder.depth * (linears(te, c.encoder) + 2.0 * te * te * c.encoder.dim));
  const double t = c.registers + p;
  const int global_blocks = c.decoder.depth / 2, frame_blocks = c.decoder.depth - global_blocks;
  macs += n * c.decoder.depth * linears(t, c.decoder) + n * frame_blocks * 2.0 * t * t * c.decoder.dim +
          global_blocks * 2.0 * (n * t) * (n * t) * c.decoder.dim;
  if (m > 0) {
    // Frame passes of the AR stack: N + M - 1 with a KV cache, N + (N+1) + ... + (N+M-1) without.
    const double passes = kv_cache ? n + m - 1 : m * n + m * (m - 1) / 2;
    const TransformerDims& a = c.ar;
    macs += passes * c.ar.depth * t * (4.0 * a.dim * a.dim + 2.0 * a.dim * a.mlp + 2.0 * (n + m) * a.dim);
  }
  const int decoders = 3 + (c.segmentation_classes > 0) + (c.motion_channels > 0);
  const TransformerDims& h = c.head_decoder;
  const double per_decoder = t * 2.0 * c.decoder.dim * h.dim + h.depth * (linears(t, h) + 2.0 * t * t * h.dim);
  macs += frames * (decoders * per_decoder + t * h.dim * (decoders - 1.0) * c.point_out + t * h.dim * c.camera_out);
  const double pixels = p * c.patch * c.patch;
  if (c.street_encoder()) {  // fine heads (points, classes, motion) and the per-patch confidence
    const double w = c.fine_width, half = w / 2, at16 = pixels / 256, at8 = pixels / 64, at4 = pixels / 16;
    auto fine = [&](double out) {
      return p * c.point_out * w + (at16 + at8) * 9 * w * w + at4 * (w * half + 9 * half * half + half * out);
    };
    macs += frames * (fine(3) + (c.segmentation_classes ? fine(c.segmentation_classes) : 0.0) +
                      (c.motion_channels ? fine(c.motion_channels) : 0.0) + pixels * c.point_out);
    macs += n * (at16 * 512 * w + at8 * 256 * w + at4 * 128 * half);  // skip projections, once per observed frame
  } else {
    macs += frames * pixels * c.point_out * (4.0 + c.segmentation_classes + c.motion_channels);
  }
  macs += frames * p * 6.0 * c.camera_out * c.camera_out;  // camera head residual MLPs run on every patch
  return macs;
}

std::vector<std::pair<std::string, Shape>> expected_tensors(const ModelConfig& c) {
  Tensors t;
  const int64_t e = c.encoder.dim, d = c.decoder.dim, p2 = static_cast<int64_t>(c.patch) * c.patch;
  t.push_back({"register_token", {1, 1, c.registers, d}});
  if (c.frame_order_rows > 0) t.push_back({"frame_order_embed", {1, c.frame_order_rows, 1, d}});
  t.push_back({"image_mean", {1, 3, 1, 1}});
  t.push_back({"image_std", {1, 3, 1, 1}});
  if (c.street_encoder()) {
    espnet::add_encoder_tensors(t, "encoder.");
    const int64_t cells = static_cast<int64_t>(c.patch / espnet::kEncoderStride) * (c.patch / espnet::kEncoderStride);
    add_linear(t, "token_embed", d, espnet::kLevelChannels[3] * cells);
    add_conv(t, "fine_skips.level4", c.fine_width, espnet::kLevelChannels[3], 1);
    add_conv(t, "fine_skips.level3", c.fine_width, espnet::kLevelChannels[2], 1);
    add_conv(t, "fine_skips.level2", c.fine_width / 2, espnet::kLevelChannels[1], 1);
  } else {
    t.push_back({"encoder.cls_token", {1, 1, e}});
    t.push_back({"encoder.pos_embed", {1, 1 + static_cast<int64_t>(c.pos_grid) * c.pos_grid, e}});
    if (c.encoder_registers > 0) t.push_back({"encoder.register_tokens", {1, c.encoder_registers, e}});
    t.push_back({"encoder.patch_embed.proj.weight", {e, 3, c.patch, c.patch}});
    t.push_back({"encoder.patch_embed.proj.bias", {e}});
    for (int i = 0; i < c.encoder.depth; ++i) add_block(t, "encoder.blocks." + std::to_string(i) + ".", c.encoder, false, true);
    add_norm(t, "encoder.norm", e);
  }
  for (int i = 0; i < c.decoder.depth; ++i) add_block(t, "decoder." + std::to_string(i) + ".", c.decoder, true, true);
  if (c.autoregressive()) {
    const std::string ar = "autoregressive_transformer.";
    const int64_t a = c.ar.dim;
    t.push_back({ar + "temporal_pos_embed.temporal_embed", {c.ar_max_frames, a}});
    t.push_back({ar + "temporal_pos_embed.spatial_embed", {c.ar_spatial_rows, a}});
    t.push_back({ar + "temporal_pos_embed.temporal_scale", {1}});
    t.push_back({ar + "temporal_pos_embed.spatial_scale", {1}});
    for (int i = 0; i < c.ar.depth; ++i) {
      const std::string b = ar + "blocks." + std::to_string(i) + ".";
      add_norm(t, b + "norm1", a);
      add_linear(t, b + "attn.qkv", 3 * a, a, false);
      add_linear(t, b + "attn.out_proj", a, a);
      add_norm(t, b + "norm2", a);
      add_linear(t, b + "mlp.0", c.ar.mlp, a);
      add_linear(t, b + "mlp.3", a, c.ar.mlp);
    }
    add_norm(t, ar + "norm", a);
    if (c.modality_decoder) add_head_decoder(t, "modality_decoder", c, c.point_out);
  }
  // The dense heads: fine heads on a street student, pi3's per-patch linear heads otherwise
  // (confidence stays per patch on both: it is smooth, and the fusion filters on it by region).
  auto add_dense_head = [&](const std::string& name, int64_t channels) {
    if (c.street_encoder()) add_fine_head(t, name, c, channels);
    else add_linear(t, name + ".proj", channels * p2, c.point_out);
  };
  add_head_decoder(t, "point_decoder", c, c.point_out);
  add_dense_head("point_head", 3);
  add_head_decoder(t, "conf_decoder", c, c.point_out);
  add_linear(t, "conf_head.proj", p2, c.point_out);
  add_head_decoder(t, "camera_decoder", c, c.camera_out);
  const int64_t k = c.camera_out;
  for (int i = 0; i < 2; ++i)
    for (int j = 1; j <= 3; ++j)
      add_linear(t, "camera_head.res_conv." + std::to_string(i) + ".res_conv" + std::to_string(j), k, k);
  add_linear(t, "camera_head.more_mlps.0", k, k);
  add_linear(t, "camera_head.more_mlps.2", k, k);
  add_linear(t, "camera_head.fc_t", 3, k);
  add_linear(t, "camera_head.fc_rot", 9, k);
  if (c.segmentation_classes > 0) {
    add_head_decoder(t, "segmentation_decoder", c, c.point_out);
    add_dense_head("segmentation_head", c.segmentation_classes);
  }
  if (c.motion_channels > 0) {
    add_head_decoder(t, "motion_decoder", c, c.point_out);
    add_dense_head("motion_head", c.motion_channels);
  }
  return t;
}

}  // namespace lfg
