#pragma once
// The architecture of a pi3 / LFG checkpoint, read from its tensor names and shapes (plus the
// optional JSON config in the safetensors __metadata__ "config" entry, for what shapes cannot tell:
// head counts, eps values, the default rollout length). The same code path loads the released pi3,
// an LFG checkpoint, and the tiny parity models. No LibTorch here.
#include <string>
#include <utility>
#include <vector>

#include "recon/model/safetensors.h"

namespace lfg {

struct TransformerDims {
  int dim = 0, depth = 0, heads = 0, mlp = 0;
  int head_dim() const { return heads > 0 ? dim / heads : 0; }
};

struct ModelConfig {
  // The image encoder. DINOv2 (pi3, LFG): a ViT on patch x patch pixels. EspNetV2: the street
  // student's eyes, ESPNetv2's encoder pretrained on Cityscapes (recon/model/espnetv2.h); its 1/16
  // level is folded into one token per patch x patch pixels (`token_embed`, patch a multiple of 16)
  // and the dense heads add its 1/4, 1/8 and 1/16 levels back (recon/model/fine_head.h), so depth and
  // classes follow image edges instead of patch blocks. Its `encoder` fields stay zero.
  enum class ImageEncoder { Dino, EspNetV2 };
  ImageEncoder image_encoder = ImageEncoder::Dino;
  bool street_encoder() const { return image_encoder == ImageEncoder::EspNetV2; }
  int fine_width = 32;              // EspNetV2: channels of the fine heads at 1/32 .. 1/8 (half at 1/4)
  int patch = 14;
  int pos_grid = 37;                // encoder pos-embed grid side: 1 + pos_grid² rows
  TransformerDims encoder;          // DINOv2 ViT (no RoPE, no QK-norm)
  int encoder_registers = 4;        // DINO register tokens
  TransformerDims decoder;          // main decoder (QK-norm, LayerScale, RoPE), even = frame, odd = global
  int registers = 5;                // pi3 register tokens per frame
  // Rows of the optional "frame_order_embed" table [1, rows, 1, decoder.dim], added to every token
  // of observed frame i before the decoder; 0 = none. pi3 and LFG leave it out: their trunk is
  // permutation-equivariant, so which way the camera went can only come from correspondences. A
  // small model cannot learn those in hours of CPU training and settles for standing still; told
  // the frames' order, it learns the drive's forward motion (see docs/training.md,
  // "Why the camera head stood still, and the frame-order table").
  int frame_order_rows = 0;
  TransformerDims head_decoder;     // point / conf / camera / segmentation / motion decoders
  int point_out = 0, camera_out = 0;  // linear_out widths (the camera head works at camera_out)
  double rope_freq = 100, layernorm_eps = 1e-6, qk_norm_eps = 1e-5;

  // LFG additions; ar.depth == 0 means a plain pi3 checkpoint.
  TransformerDims ar;               // causal temporal transformer over 2·decoder.dim tokens
  int ar_max_frames = 10, ar_spatial_rows = 4096;
  double ar_layernorm_eps = 1e-5;
  int future_frames = 0;            // default rollout length M
  int segmentation_classes = 0;     // 0 = no segmentation head
  int motion_channels = 0;          // 0 = no motion head
  bool modality_decoder = false;    // built by the LFG fork, never used by its forward
  // Training resolution of a checkpoint trained by `lfg4d train` (metadata input_width/height); the
  // predictor runs at it unless told otherwise. 0 = the kind's rule (pi3 pixel budget, LFG 518x294).
  int input_width = 0, input_height = 0;

  bool autoregressive() const { return ar.depth > 0; }
  std::string kind() const { return autoregressive() ? "lfg" : "pi3"; }
  std::string summary() const;      // one line for logs and `lfg4d doctor`
  std::string to_json() const;      // the metadata "config" entry (the fixtures' key names)
  int64_t parameter_count() const;  // every tensor of expected_tensors(), buffers included

  static ModelConfig pi3_full();    // the released yyfz233/Pi3
};

// Reads the architecture from a checkpoint. Throws lfg::Error naming the file when a tensor that
// defines a size is missing or the sizes are inconsistent.
ModelConfig infer_model_config(const SafetensorsFile& file);

// Why a config cannot be built (a zero or negative size, a width its head count does not divide, a
// size beyond any real model's, a non-finite eps), or "" when it can. Checked for checkpoints and
// training configs alike, before any division by a head count or patch size.
std::string model_config_problem(const ModelConfig& config);

// Multiply-accumulates of one forward over `observed` frames of width x height rolling out `future`
// frames (Linear, Conv, q·kᵀ and attention·v; FLOPs ≈ 2 × MACs), for benchmark figures.
double estimate_forward_macs(const ModelConfig& config, int observed, int future, int width, int height,
                             bool kv_cache = true);

// Every tensor such a model has, in state_dict order, with its shape.
std::vector<std::pair<std::string, Shape>> expected_tensors(const ModelConfig& config);

}  // namespace lfg
