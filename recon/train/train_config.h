#pragma once
// The configuration of one training run (`lfg4d train --config C.json`), read from JSON. Every key
// is optional except "model"; unknown keys are errors (a typo must not silently train the default).
// The defaults are the paper's recipe (Sec. 4.1, supplement A) where it applies to a model trained
// from scratch; recon/train/configs/ holds the config of the bundled model.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "recon/model/model_config.h"

namespace lfg::train {

// A stage switches loss terms on; later stages keep the earlier terms (the paper trains end-to-end
// in every stage: geometry and pose, then + segmentation, then + motion).
struct StageConfig {
  std::string name;  // "geometry", "segmentation", "motion" or "all"
  int steps = 0;
};

struct AugmentConfig {  // student-only photometric augmentation (VGGT-style, supplement A)
  double brightness = 0.4, contrast = 0.4, saturation = 0.4, hue = 0.1;
  double grayscale_p = 0.1, blur_p = 0.2, blur_sigma_min = 0.1, blur_sigma_max = 2.0;
  double white_balance = 0;     // per-channel gains drawn in 1 +- this
  double noise_sigma_max = 0;   // Gaussian noise sigma drawn in [0, this] (in [0,1] units)
  double jpeg_p = 0;            // probability of JPEG compression, quality drawn in [jpeg_quality_min, 95]
  int jpeg_quality_min = 30;
  bool enabled = true;
};

struct DataConfig {
  std::string source = "synthetic";     // or "teacher_files"
  std::filesystem::path teacher_dir;    // teacher .npz (as `lfg4d predict` writes them) for teacher_files
  int validation_files = 1;             // teacher_files: the last K files (sorted by name) are held out
  double teacher_min_confidence = 0.1;  // teacher_files: geometry counts where the teacher's confidence exceeds this
  std::vector<double> hz{2, 5, 10};     // synthetic: frame rates drawn at random per clip
  uint64_t train_seed = 1;              // synthetic: clip seeds train_seed + k (k = step * batch + b)
  uint64_t validation_seed = 1000000;   // synthetic: held-out clip seeds validation_seed + i
  int validation_clips = 4;
  int max_start_frame = 20;             // synthetic: the clip starts at a random frame in [0, this]
  int render_threads = 1;
  bool vary_camera = false;             // synthetic: a camera per clip seed (recon/synth/world.h SynthOptions)
  bool vary_light = false;              // synthetic: a light (time of day, overcast) per clip seed
  // Real data mixed into the run. Each step's whole batch comes from one source, drawn with these
  // weights (normalised): "base" is the source above (synthetic or teacher_files).
  std::filesystem::path camvid_dir;          // real semantic labels (recon/datasets/camvid.h); "" = none
  std::vector<std::filesystem::path> videos; // real unlabelled clips for the photometric loss
  double mix_base = 1.0, mix_camvid = 0.0, mix_video = 0.0;
  int camvid_validation_windows = 4;         // CamVid val windows in the validation loss
  int video_max_stride = 3;                  // video: a window takes every k-th frame, k in 1..this
  double video_validation_fraction = 0.15;   // video: the last part of each clip is held out
  int video_validation_windows = 2;          // per clip
  // video: a street segmenter (ESPNetv2 checkpoint) whose classes of every frame are the semantic
  // targets of the video windows, future frames included; "" = the windows train geometry only.
  std::filesystem::path video_teacher;
};

struct OptimConfig {
  double lr = 1e-3, weight_decay = 0.05, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  int warmup_steps = 100;
  double warmup_start = 0.1;  // warm-up starts at this fraction of lr
  double final_lr = 0.0;      // cosine decays to this fraction of lr
  double grad_clip = 1.0;
};

struct LossConfig {  // see recon/train/losses.h
  double points = 1.0, confidence = 0.05, pose = 1.0, translation = 5.0, segmentation = 1.0, motion = 1.0;
  double motion_pos_weight = 1.0;
  double future = 10.0, huber_delta = 0.1, conf_threshold = 0.05;
  double photometric = 1.0, ssim = 0.85, smoothness = 1e-3, geometry_consistency = 0.0;
  double photometric_future = 10.0;  // the photometric term's omega; `future` unless the config says
  double rays = 0.0;  // pinhole rays on frames without geometry targets (pinhole_loss.h; 0 = off, so older configs reproduce)
  double road_geometry = 0.0;  // road-plane and road-contact depth on real frames (road_geometry_loss.h; 0 = off)
  bool road_geometry_per_row = false;  // that term averaged per image row (RoadWeighting::kPerRow; off: older configs reproduce)
  bool residual_warp = false;  // the photometric warp by the motion alone (photometric_loss.h's Warp; off: older configs reproduce)
  std::array<double, 7> class_weights{0.5, 1.2, 1.6, 1.8, 1.8, 0.3, 0.2};
};

struct TrainConfig {
  ModelConfig model;           // "model": the checkpoint config keys (as in a checkpoint's metadata)
  int input_width = 224, input_height = 126;  // multiples of the patch size; stored in the checkpoint
  std::filesystem::path init;  // optional weights to start from (a previous stage's output)
  // A street student (model.image_encoder "espnetv2"): the authors' ESPNetv2 checkpoint whose
  // encoder it starts from (after init), and whether that encoder stays as it is (no gradients,
  // BatchNorm always on its Cityscapes statistics) or is fine-tuned with the rest.
  std::filesystem::path encoder_init;
  bool freeze_encoder = true;
  double encoder_lr_scale = 0.1;  // a fine-tuned encoder's rate, as a fraction of the schedule's
  uint64_t init_seed = 1;      // random initialisation when there is no init
  int observed = 3, future = 3;
  int batch = 2;
  std::vector<StageConfig> stages{{"all", 1000}};
  OptimConfig optim;
  LossConfig losses;
  DataConfig data;
  AugmentConfig augment;
  uint64_t seed = 0;            // dropout and augmentation streams
  int checkpoint_every = 100;   // steps; also writes --out, so a stopped run leaves usable weights
  int validation_every = 100;
  int threads = 1;              // LibTorch intra-op threads

  int total_steps() const;
  // The stage running at `step` (0-based).
  const StageConfig& stage_at(int step) const;
  std::string to_json() const;  // the resolved config, stored with the checkpoint
};

// Reads and validates a config. Throws lfg::Error naming the file and the offending key.
TrainConfig load_train_config(const std::filesystem::path& path);
TrainConfig parse_train_config(const std::string& json_text, const std::string& source_name);

// The inverse of ModelConfig::to_json for the keys a config file gives (fixture key names:
// enc_embed_dim, dec_depth, ar_n_layers, ...). Missing keys take the full-size LFG values' shape
// rules: head counts from the widths, MLP ratio 4.
ModelConfig model_config_from_json(const std::string& json_text, const std::string& source_name);

}  // namespace lfg::train
