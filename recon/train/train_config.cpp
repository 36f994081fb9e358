#include "recon/train/train_config.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <type_traits>

#include "recon/error.h"
#include "recon/network_view.h"
#include "recon/file_read.h"
#include "recon/json_integer.h"

namespace lfg::train {
namespace {

using nlohmann::json;

// Reads keys of one JSON object and rejects the ones nobody asked for.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string where, std::string source)
      : object_(object), where_(std::move(where)), source_(std::move(source)) {
    if (!object_.is_object()) fail("", "is not a JSON object");
  }
  ~ObjectReader() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (const auto& [key, value] : object_.items())
      if (!used_.count(key)) fail(key, "is not a known key");
  }
  template <class T>
  void get(const char* key, T& value) {
    used_.insert(key);
    if (!object_.contains(key)) return;
    const json& v = object_.at(key);
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      constexpr int64_t lo = static_cast<int64_t>(std::numeric_limits<T>::min());
      constexpr int64_t hi = static_cast<int64_t>(std::min<uint64_t>(std::numeric_limits<T>::max(), INT64_MAX));
      if (!json_integer_in(v, lo, hi)) fail(key, "must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    try {
      value = v.get<T>();
    } catch (const json::exception&) {
      fail(key, "has the wrong type");
    }
  }
  void path(const char* key, std::filesystem::path& value) {
    std::string s = value.string();
    get(key, s);
    value = s;
  }
  bool has(const char* key) const { return object_.contains(key); }
  const json& child(const char* key) {
    used_.insert(key);
    return object_.at(key);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw file_error(source_, "config " + (key.empty() ? where_ : where_ + "." + key) + " " + what);
  }

 private:
  const json& object_;
  std::string where_, source_;
  std::set<std::string> used_;
};

constexpr int kMaxWidth = 1 << 20;  // far wider than any transformer; keeps width x MLP ratio in an int

void read_dims(ObjectReader& r, const std::string& prefix, TransformerDims& d, const char* dim_key,
               const char* depth_key, const char* heads_key, const char* mlp_ratio_key, int default_head_dim) {
  r.get(dim_key, d.dim);
  r.get(depth_key, d.depth);
  d.heads = std::max(1, d.dim / default_head_dim);
  r.get(heads_key, d.heads);
  double ratio = 4.0;
  if (mlp_ratio_key) r.get(mlp_ratio_key, ratio);
  if (!(ratio > 0 && ratio <= 64)) r.fail(prefix, "MLP ratio must be in (0, 64]");
  // Checked before the MLP width is computed: 64 x a width near INT_MAX would overflow it
  // (fuzz_train_config, UBSan).
  if (d.dim <= 0 || d.dim > kMaxWidth || d.depth <= 0 || d.heads <= 0 || d.dim % d.heads)
    r.fail(prefix, "needs a positive width of at most " + std::to_string(kMaxWidth) +
                       " divisible by its head count and a positive depth");
  d.mlp = static_cast<int>(ratio * d.dim + 0.5);
}

}  // namespace

ModelConfig model_config_from_json(const std::string& json_text, const std::string& source) {
  const json j = json::parse(json_text, nullptr, false);
  if (j.is_discarded()) throw file_error(source, "model config is not valid JSON");
  ModelConfig c;
  ObjectReader r(j, "model", source);
  std::string encoder = "dino";
  r.get("image_encoder", encoder);
  if (encoder != "dino" && encoder != "espnetv2") r.fail("image_encoder", "'" + encoder + "' is not dino or espnetv2");
  r.get("patch_size", c.patch);
  if (c.patch < 1 || c.patch > 1024) r.fail("patch_size", "must be in 1..1024");
  if (encoder == "espnetv2") {  // ESPNetv2's own layout: no ViT keys
    c.image_encoder = ModelConfig::ImageEncoder::EspNetV2;
    c.pos_grid = 1;
    c.encoder_registers = 0;
    r.get("fine_width", c.fine_width);
  } else {
    int img = c.pos_grid * c.patch;
    r.get("enc_img_size", img);
    c.pos_grid = img / c.patch;
    read_dims(r, "enc", c.encoder, "enc_embed_dim", "enc_depth", "enc_num_heads", "enc_mlp_ratio", 64);
    r.get("enc_num_register_tokens", c.encoder_registers);
  }
  read_dims(r, "dec", c.decoder, "dec_embed_dim", "dec_depth", "dec_num_heads", "dec_mlp_ratio", 64);
  r.get("num_register_tokens", c.registers);
  r.get("frame_order_embedding", c.frame_order_rows);
  read_dims(r, "head_dec", c.head_decoder, "head_dec_embed_dim", "head_dec_depth", "head_dec_num_heads",
            "head_dec_mlp_ratio", 64);
  c.point_out = c.head_decoder.dim;
  c.camera_out = c.head_decoder.dim / 2;
  r.get("point_dec_out_dim", c.point_out);
  r.get("camera_dec_out_dim", c.camera_out);
  r.get("rope_freq", c.rope_freq);
  r.get("layernorm_eps", c.layernorm_eps);
  r.get("qk_norm_eps", c.qk_norm_eps);
  int ar_layers = 0;
  r.get("ar_n_layers", ar_layers);
  if (ar_layers > 0) {
    c.ar.dim = 2 * c.decoder.dim;
    c.ar.depth = ar_layers;
    c.ar.heads = std::max(1, c.ar.dim / 256);
    r.get("ar_n_heads", c.ar.heads);
    c.ar.mlp = 3 * c.decoder.dim;
    r.get("ar_d_ff", c.ar.mlp);
    r.get("ar_max_seq_len", c.ar_max_frames);
    r.get("ar_max_spatial_len", c.ar_spatial_rows);
    r.get("ar_layernorm_eps", c.ar_layernorm_eps);
    c.future_frames = 3;
    r.get("n_future_frames", c.future_frames);
    r.get("has_modality_decoder", c.modality_decoder);
    if (c.ar.heads <= 0 || c.ar.dim % c.ar.heads) r.fail("ar_n_heads", "does not divide the AR width (twice dec_embed_dim)");
  }
  r.get("input_width", c.input_width);
  r.get("input_height", c.input_height);
  r.get("segmentation_num_classes", c.segmentation_classes);
  r.get("motion_channels", c.motion_channels);
  if (!c.street_encoder() && c.decoder.dim != c.encoder.dim) r.fail("dec_embed_dim", "must equal enc_embed_dim");
  if (c.decoder.head_dim() % 4 || c.head_decoder.head_dim() % 4)
    r.fail("dec_num_heads", "must leave head dims divisible by 4 (RoPE-2D)");
  if (const std::string problem = model_config_problem(c); !problem.empty()) r.fail("", problem);
  return c;
}

int TrainConfig::total_steps() const {
  int n = 0;
  for (const StageConfig& s : stages) n += s.steps;
  return n;
}

const StageConfig& TrainConfig::stage_at(int step) const {
  int end = 0;
  for (const StageConfig& s : stages) {
    end += s.steps;
    if (step < end) return s;
  }
  return stages.back();
}

TrainConfig parse_train_config(const std::string& text, const std::string& source) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw file_error(source, "is not valid JSON");
  TrainConfig c;
  ObjectReader r(j, "", source);
  if (!r.has("model")) r.fail("model", "is missing");
  c.model = model_config_from_json(r.child("model").dump(), source);
  if (c.model.input_width > 0) c.input_width = c.model.input_width;
  if (c.model.input_height > 0) c.input_height = c.model.input_height;
  r.get("input_width", c.input_width);
  r.get("input_height", c.input_height);
  r.path("init", c.init);
  r.path("encoder_init", c.encoder_init);
  r.get("freeze_encoder", c.freeze_encoder);
  r.get("encoder_lr_scale", c.encoder_lr_scale);
  if (!(c.encoder_lr_scale > 0 && c.encoder_lr_scale <= 10)) r.fail("encoder_lr_scale", "must be a number in (0, 10]");
  if (!c.encoder_init.empty() && !c.model.street_encoder())
    r.fail("encoder_init", "needs a street student (model.image_encoder \"espnetv2\")");
  r.get("init_seed", c.init_seed);
  r.get("observed", c.observed);
  r.get("future", c.future);
  r.get("batch", c.batch);
  r.get("seed", c.seed);
  r.get("checkpoint_every", c.checkpoint_every);
  r.get("validation_every", c.validation_every);
  r.get("threads", c.threads);
  if (r.has("stages")) {
    const json& stages = r.child("stages");
    if (!stages.is_array() || stages.empty()) r.fail("stages", "must be a non-empty array");
    c.stages.clear();
    for (const json& s : stages) {
      StageConfig stage;
      ObjectReader sr(s, "stages[]", source);
      sr.get("name", stage.name);
      sr.get("steps", stage.steps);
      if (stage.name != "geometry" && stage.name != "segmentation" && stage.name != "motion" && stage.name != "all")
        sr.fail("name", "'" + stage.name + "' is not geometry, segmentation, motion or all");
      if (stage.steps <= 0) sr.fail("steps", "must be positive");
      c.stages.push_back(stage);
    }
  }
  if (r.has("optimizer")) {
    ObjectReader o(r.child("optimizer"), "optimizer", source);
    o.get("lr", c.optim.lr);
    o.get("weight_decay", c.optim.weight_decay);
    o.get("beta1", c.optim.beta1);
    o.get("beta2", c.optim.beta2);
    o.get("eps", c.optim.eps);
    o.get("warmup_steps", c.optim.warmup_steps);
    o.get("warmup_start", c.optim.warmup_start);
    o.get("final_lr", c.optim.final_lr);
    o.get("grad_clip", c.optim.grad_clip);
    // Checked here by key: LibTorch would refuse a negative rate with a stack trace, and convert one
    // of 1e308 to float with "value cannot be converted ... without overflow", naming neither.
    const OptimConfig& p = c.optim;
    if (!(p.lr > 0 && p.lr <= 1)) o.fail("lr", "must be a number in (0, 1]");
    if (!(p.weight_decay >= 0 && p.weight_decay <= 10)) o.fail("weight_decay", "must be a number in [0, 10]");
    if (!(p.beta1 >= 0 && p.beta1 < 1)) o.fail("beta1", "must be a number in [0, 1)");
    if (!(p.beta2 >= 0 && p.beta2 < 1)) o.fail("beta2", "must be a number in [0, 1)");
    if (!(p.eps > 0 && p.eps <= 1)) o.fail("eps", "must be a number in (0, 1]");
    if (p.warmup_steps < 0) o.fail("warmup_steps", "must be 0 or more");
    if (!(p.warmup_start >= 0 && p.warmup_start <= 1)) o.fail("warmup_start", "must be a number in [0, 1]");
    if (!(p.final_lr >= 0 && p.final_lr <= 1)) o.fail("final_lr", "must be a number in [0, 1]");
    if (!(p.grad_clip > 0 && p.grad_clip <= 1e6)) o.fail("grad_clip", "must be a number in (0, 1e6]");
  }
  if (r.has("losses")) {
    ObjectReader l(r.child("losses"), "losses", source);
    l.get("points", c.losses.points);
    l.get("confidence", c.losses.confidence);
    l.get("pose", c.losses.pose);
    l.get("translation", c.losses.translation);
    l.get("segmentation", c.losses.segmentation);
    l.get("motion", c.losses.motion);
    l.get("motion_pos_weight", c.losses.motion_pos_weight);
    l.get("future", c.losses.future);
    l.get("huber_delta", c.losses.huber_delta);
    l.get("conf_threshold", c.losses.conf_threshold);
    l.get("class_weights", c.losses.class_weights);
    l.get("photometric", c.losses.photometric);
    c.losses.photometric_future = c.losses.future;  // older configs reproduce
    l.get("photometric_future", c.losses.photometric_future);
    l.get("ssim", c.losses.ssim);
    l.get("smoothness", c.losses.smoothness);
    l.get("geometry_consistency", c.losses.geometry_consistency);
    l.get("rays", c.losses.rays);
    l.get("residual_warp", c.losses.residual_warp);
    l.get("road_geometry", c.losses.road_geometry);
    l.get("road_geometry_per_row", c.losses.road_geometry_per_row);
    if (!(c.losses.ssim >= 0 && c.losses.ssim <= 1)) l.fail("ssim", "must be in [0, 1]");
    if (!(c.losses.road_geometry >= 0)) l.fail("road_geometry", "must be 0 or more");
  }
  if (r.has("data")) {
    ObjectReader d(r.child("data"), "data", source);
    d.get("source", c.data.source);
    d.path("teacher_dir", c.data.teacher_dir);
    d.get("validation_files", c.data.validation_files);
    d.get("teacher_min_confidence", c.data.teacher_min_confidence);
    d.get("hz", c.data.hz);
    d.get("train_seed", c.data.train_seed);
    d.get("validation_seed", c.data.validation_seed);
    d.get("validation_clips", c.data.validation_clips);
    d.get("max_start_frame", c.data.max_start_frame);
    d.get("render_threads", c.data.render_threads);
    d.get("vary_camera", c.data.vary_camera);
    d.get("vary_light", c.data.vary_light);
    d.path("camvid_dir", c.data.camvid_dir);
    std::vector<std::string> videos;
    d.get("videos", videos);
    d.path("video_teacher", c.data.video_teacher);
    c.data.videos.assign(videos.begin(), videos.end());
    if (d.has("mix")) {
      ObjectReader m(d.child("mix"), "data.mix", source);
      m.get("base", c.data.mix_base);
      m.get("camvid", c.data.mix_camvid);
      m.get("video", c.data.mix_video);
    }
    d.get("camvid_validation_windows", c.data.camvid_validation_windows);
    d.get("video_max_stride", c.data.video_max_stride);
    d.get("video_validation_fraction", c.data.video_validation_fraction);
    d.get("video_validation_windows", c.data.video_validation_windows);
    for (double w : {c.data.mix_base, c.data.mix_camvid, c.data.mix_video})
      if (!(w >= 0 && w <= 1e6)) d.fail("mix", "weights must be in [0, 1e6]");
    if (!(c.data.mix_base + c.data.mix_camvid + c.data.mix_video > 0)) d.fail("mix", "needs a positive weight");
    if (c.data.mix_camvid > 0 && c.data.camvid_dir.empty()) d.fail("camvid_dir", "is needed for mix.camvid > 0");
    if (c.data.mix_video > 0 && c.data.videos.empty()) d.fail("videos", "must list a clip for mix.video > 0");
    if (c.data.video_max_stride < 1 || c.data.video_max_stride > 100) d.fail("video_max_stride", "must be in 1..100");
    if (!(c.data.video_validation_fraction >= 0 && c.data.video_validation_fraction < 1))
      d.fail("video_validation_fraction", "must be in [0, 1)");
    if (c.data.camvid_validation_windows < 0 || c.data.camvid_validation_windows > 10000 ||
        c.data.video_validation_windows < 0 || c.data.video_validation_windows > 10000)
      d.fail("camvid_validation_windows", "and video_validation_windows must be in 0..10000");
    if (c.data.source != "synthetic" && c.data.source != "teacher_files")
      d.fail("source", "'" + c.data.source + "' is not synthetic or teacher_files");
    if (c.data.source == "teacher_files" && c.data.teacher_dir.empty()) d.fail("teacher_dir", "is needed for teacher_files");
    if (c.data.hz.empty()) d.fail("hz", "must list at least one rate");
    for (double hz : c.data.hz)
      if (!(hz > 0 && hz <= 1000)) d.fail("hz", "rates must be in (0, 1000]");
    // The synthetic clip starts at a random frame in [0, max_start_frame]: its street is built that far.
    if (c.data.max_start_frame < 0 || c.data.max_start_frame > 100000) d.fail("max_start_frame", "must be in 0..100000");
    if (c.data.render_threads < 1) d.fail("render_threads", "must be positive");
    if (c.data.validation_clips < 0 || c.data.validation_clips > 100000) d.fail("validation_clips", "must be in 0..100000");
    if (c.data.validation_files < 0) d.fail("validation_files", "must not be negative");
    if (!std::isfinite(c.data.teacher_min_confidence)) d.fail("teacher_min_confidence", "must be a finite number");
  }
  if (r.has("augment")) {
    ObjectReader a(r.child("augment"), "augment", source);
    a.get("enabled", c.augment.enabled);
    a.get("brightness", c.augment.brightness);
    a.get("contrast", c.augment.contrast);
    a.get("saturation", c.augment.saturation);
    a.get("hue", c.augment.hue);
    a.get("grayscale_p", c.augment.grayscale_p);
    a.get("blur_p", c.augment.blur_p);
    a.get("blur_sigma_min", c.augment.blur_sigma_min);
    a.get("blur_sigma_max", c.augment.blur_sigma_max);
    a.get("white_balance", c.augment.white_balance);
    a.get("noise_sigma_max", c.augment.noise_sigma_max);
    a.get("jpeg_p", c.augment.jpeg_p);
    a.get("jpeg_quality_min", c.augment.jpeg_quality_min);
    if (c.augment.white_balance < 0 || c.augment.white_balance >= 1) a.fail("white_balance", "must be in [0, 1)");
    if (c.augment.noise_sigma_max < 0 || c.augment.noise_sigma_max > 0.5) a.fail("noise_sigma_max", "must be in [0, 0.5]");
    if (c.augment.jpeg_quality_min < 1 || c.augment.jpeg_quality_min > 95) a.fail("jpeg_quality_min", "must be in 1..95");
  }
  if (!patch_size_problem({c.input_width, c.input_height}, c.model.patch).empty())
    r.fail("input_width", "and input_height must be positive multiples of the patch size " +
                              std::to_string(c.model.patch));
  if (c.observed < 1 || c.future < 0 || c.observed + c.future > 1024)
    r.fail("observed", "must be >= 1 (and future >= 0, together at most 1024)");
  if (c.input_width > 16384 || c.input_height > 16384) r.fail("input_width", "and input_height must be at most 16384");
  if (c.future > 0 && !c.model.autoregressive()) r.fail("future", "needs an AR transformer (model.ar_n_layers > 0)");
  if (c.model.autoregressive() && c.observed + c.future > c.model.ar_max_frames)
    r.fail("future", "observed + future exceeds model.ar_max_seq_len");
  if (c.batch < 1 || c.batch > 4096 || c.threads < 1 || c.checkpoint_every < 1 || c.validation_every < 1)
    r.fail("batch", "batch (at most 4096), threads, checkpoint_every and validation_every must be positive");
  c.model.future_frames = c.future;
  c.model.input_width = c.input_width;  // stored in the checkpoint: the predictor runs at it
  c.model.input_height = c.input_height;
  return c;
}

TrainConfig load_train_config(const std::filesystem::path& path) {
  return parse_train_config(read_text_file(path), path.string());
}

std::string TrainConfig::to_json() const {
  json stages_json = json::array();
  for (const StageConfig& s : stages) stages_json.push_back({{"name", s.name}, {"steps", s.steps}});
  json videos_json = json::array();
  for (const auto& v : data.videos) videos_json.push_back(v.string());
  json j = {{"model", json::parse(model.to_json())},
            {"input_width", input_width},
            {"input_height", input_height},
            {"init", init.string()},
            {"encoder_init", encoder_init.string()},
            {"freeze_encoder", freeze_encoder},
            {"init_seed", init_seed},
            {"observed", observed},
            {"future", future},
            {"batch", batch},
            {"stages", stages_json},
            {"optimizer",
             {{"lr", optim.lr}, {"weight_decay", optim.weight_decay}, {"beta1", optim.beta1}, {"beta2", optim.beta2},
              {"eps", optim.eps}, {"warmup_steps", optim.warmup_steps}, {"warmup_start", optim.warmup_start},
              {"final_lr", optim.final_lr}, {"grad_clip", optim.grad_clip}}},
            {"losses",
             {{"points", losses.points}, {"confidence", losses.confidence}, {"pose", losses.pose},
              {"translation", losses.translation}, {"segmentation", losses.segmentation}, {"motion", losses.motion},
              {"motion_pos_weight", losses.motion_pos_weight},
              {"future", losses.future}, {"huber_delta", losses.huber_delta}, {"conf_threshold", losses.conf_threshold},
              {"class_weights", losses.class_weights}, {"photometric", losses.photometric},
              {"photometric_future", losses.photometric_future}, {"ssim", losses.ssim},
              {"smoothness", losses.smoothness}, {"geometry_consistency", losses.geometry_consistency},
              {"rays", losses.rays}}},
            {"data",
             {{"source", data.source}, {"teacher_dir", data.teacher_dir.string()},
              {"validation_files", data.validation_files}, {"teacher_min_confidence", data.teacher_min_confidence},
              {"hz", data.hz}, {"train_seed", data.train_seed}, {"validation_seed", data.validation_seed},
              {"validation_clips", data.validation_clips}, {"max_start_frame", data.max_start_frame},
              {"render_threads", data.render_threads}, {"vary_camera", data.vary_camera},
              {"vary_light", data.vary_light}, {"camvid_dir", data.camvid_dir.string()},
              {"videos", videos_json},
              {"mix", {{"base", data.mix_base}, {"camvid", data.mix_camvid}, {"video", data.mix_video}}},
              {"camvid_validation_windows", data.camvid_validation_windows},
              {"video_max_stride", data.video_max_stride},
              {"video_validation_fraction", data.video_validation_fraction},
              {"video_validation_windows", data.video_validation_windows},
              {"video_teacher", data.video_teacher.string()}}},
            {"augment",
             {{"enabled", augment.enabled}, {"brightness", augment.brightness}, {"contrast", augment.contrast},
              {"saturation", augment.saturation}, {"hue", augment.hue}, {"grayscale_p", augment.grayscale_p},
              {"blur_p", augment.blur_p}, {"blur_sigma_min", augment.blur_sigma_min},
              {"blur_sigma_max", augment.blur_sigma_max}, {"white_balance", augment.white_balance},
              {"noise_sigma_max", augment.noise_sigma_max}, {"jpeg_p", augment.jpeg_p},
              {"jpeg_quality_min", augment.jpeg_quality_min}}},
            {"seed", seed},
            {"checkpoint_every", checkpoint_every},
            {"validation_every", validation_every},
            {"threads", threads}};
  // Only where they act, so the states of older runs read the same with or without the keys.
  if (model.street_encoder() && !freeze_encoder) j["encoder_lr_scale"] = encoder_lr_scale;
  if (losses.residual_warp) j["losses"]["residual_warp"] = true;
  if (losses.road_geometry != 0) j["losses"]["road_geometry"] = losses.road_geometry;
  if (losses.road_geometry_per_row) j["losses"]["road_geometry_per_row"] = true;
  return j.dump(1);
}

}  // namespace lfg::train
