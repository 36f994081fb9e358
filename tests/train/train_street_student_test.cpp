// The street student (ModelConfig::ImageEncoder::EspNetV2): ESPNetv2's pretrained encoder as the
// eyes of a small LFG, with fine dense heads. Its checkpoint layout is the modules' own, the
// transplant takes exactly the authors' encoder tensors, a trained student starts from them and a
// frozen encoder stays so, and future frames see the last observed frame's levels.
// (In the train area because it needs LibTorch, which the model tests keep out.)
#include <gtest/gtest.h>

#include <map>

#include "recon/bundled_model.h"
#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/model/random_weights.h"
#include "recon/model/safetensors.h"
#include "recon/model/street_segmenter.h"
#include "recon/train/samples.h"
#include "recon/train/trainer.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

// The tiny LFG of the model tests with ESPNetv2's eyes: no ViT, 32-pixel patches, narrow fine heads.
ModelConfig street_config() {
  ModelConfig c = test::tiny_config(true);
  c.image_encoder = ModelConfig::ImageEncoder::EspNetV2;
  c.encoder = {};
  c.patch = 32;
  c.pos_grid = 1;
  c.encoder_registers = 0;
  c.fine_width = 8;
  c.ar_spatial_rows = 16;
  return c;
}

std::map<std::string, Shape> module_tensors(net::Pi3Net& net) {
  std::map<std::string, Shape> out;
  for (const auto& item : net->named_parameters()) out[item.key()] = item.value().sizes().vec();
  for (const auto& item : net->named_buffers()) out[item.key()] = item.value().sizes().vec();
  return out;
}

std::vector<float> file_values(const SafetensorsFile& file, const std::string& name) {
  const TensorEntry& e = file.at(name);
  std::vector<float> v(static_cast<size_t>(shape_count(e.shape)));
  file.read_float(e, v.data());
  return v;
}

std::vector<float> tensor_values(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

TEST(StreetStudent, TheTorchFreeLayoutIsEveryTensorOfTheModules) {
  const ModelConfig config = street_config();
  net::Pi3Net net(config);
  std::map<std::string, Shape> listed;
  for (const auto& [name, shape] : expected_tensors(config)) listed[name] = shape;
  EXPECT_EQ(listed, module_tensors(net));
  EXPECT_GT(listed.count("encoder.level4.6.module_act.weight"), 0u);
  EXPECT_GT(listed.count("point_head.refine4.weight"), 0u);
}

TEST(StreetStudent, ACheckpointReadsBackAsTheSameNetwork) {
  const fs::path dir = test::scratch_dir("street_roundtrip");
  write_random_weights(dir / "a.safetensors", street_config(), 5);
  ModelConfig read;
  net::Pi3Net a = net::load_net(dir / "a.safetensors", &read);
  EXPECT_TRUE(read.street_encoder());
  EXPECT_EQ(read.patch, 32);
  EXPECT_EQ(read.fine_width, 8);
  EXPECT_EQ(read.segmentation_classes, 7);
  EXPECT_EQ(read.motion_channels, 1);
  EXPECT_EQ(read.to_json(), street_config().to_json());
  EXPECT_NE(read.summary().find("ESPNetv2 encoder"), std::string::npos) << read.summary();

  torch::manual_seed(3);
  const torch::Tensor images = torch::rand({1, 3, 3, 64, 96});
  torch::NoGradGuard no_grad;
  a->eval();
  const net::NetOutputs out = a->forward(images, 2);
  EXPECT_EQ(out.local_points.sizes(), (std::vector<int64_t>{1, 5, 64, 96, 3}));
  EXPECT_EQ(out.conf.sizes(), (std::vector<int64_t>{1, 5, 64, 96, 1}));
  EXPECT_EQ(out.segmentation.sizes(), (std::vector<int64_t>{1, 5, 64, 96, 7}));
  EXPECT_EQ(out.motion.sizes(), (std::vector<int64_t>{1, 5, 64, 96, 1}));
  net::save_net(a, dir / "b.safetensors");
  net::Pi3Net b = net::load_net(dir / "b.safetensors");
  b->eval();
  const net::NetOutputs again = b->forward(images, 2);
  EXPECT_TRUE(torch::equal(out.local_points, again.local_points));
  EXPECT_TRUE(torch::equal(out.segmentation, again.segmentation));
}

TEST(StreetStudent, TheTransplantTakesExactlyTheTeachersEncoder) {
  const fs::path teacher = bundled_teacher_path();
  LFG_REQUIRE_FILE(teacher);
  net::Pi3Net net(street_config());
  net::transplant_street_encoder(net, teacher);
  const SafetensorsFile file = SafetensorsFile::open(teacher);
  size_t teacher_encoder_tensors = 0;
  for (const auto& e : file.tensors()) teacher_encoder_tensors += e.name.rfind("base_net.", 0) == 0;
  size_t compared = 0;
  auto check = [&](const std::string& name, const torch::Tensor& value) {
    EXPECT_EQ(tensor_values(value), file_values(file, "base_net." + name)) << name;
    ++compared;
  };
  for (const auto& item : net->street_encoder->named_parameters()) check(item.key(), item.value());
  for (const auto& item : net->street_encoder->named_buffers()) check(item.key(), item.value());
  EXPECT_EQ(compared, teacher_encoder_tensors) << "every encoder tensor of the teacher, no other";

  // The student's eyes see what the teacher's do: its level 4 equals the teacher's reference forward.
  torch::manual_seed(4);
  const torch::Tensor rgb = torch::rand({1, 3, 64, 96});
  NpyArray images;
  images.dtype = "<f4";
  images.shape = {1, 3, 64, 96};
  const std::vector<float> pixels = tensor_values(rgb);
  images.data.assign(reinterpret_cast<const uint8_t*>(pixels.data()),
                     reinterpret_cast<const uint8_t*>(pixels.data() + pixels.size()));
  const auto reference = StreetSegmenter::load(teacher).run_arrays(images);
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor normalised = (rgb - net->image_mean) / net->image_std;
  const std::vector<float> ours = tensor_values(net->street_encoder->forward(normalised).level4);
  const std::vector<float> theirs = reference.at("level4").values<float>();
  ASSERT_EQ(ours.size(), theirs.size());
  double worst = 0, largest = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    worst = std::max(worst, std::abs(double(ours[i]) - theirs[i]));
    largest = std::max(largest, std::abs(double(theirs[i])));
  }
  EXPECT_LT(worst, 1e-5 * largest);
}

TEST(StreetStudent, TheTransplantRefusesACheckpointWithoutTheEncoder) {
  const fs::path dir = test::scratch_dir("street_bad_teacher");
  write_random_weights(dir / "pi3.safetensors", street_config(), 2);  // encoder.* keys, not base_net.*
  net::Pi3Net net(street_config());
  try {
    net::transplant_street_encoder(net, dir / "pi3.safetensors");
    FAIL() << "a file without base_net.* was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pi3.safetensors"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("base_net.level1"), std::string::npos) << e.what();
  }
}

TEST(StreetStudent, FutureFramesSeeTheLastObservedFramesLevels) {
  net::FineSkips skips{torch::arange(2 * 3 * 2).view({6, 2, 1, 1}).to(torch::kFloat),
                       torch::arange(6).view({6, 1, 1, 1}).to(torch::kFloat),
                       torch::arange(6).view({6, 1, 1, 1}).to(torch::kFloat)};
  const net::FineSkips all = skips.extended(2, 3, 5);  // 2 clips x 3 observed -> 5 frames each
  ASSERT_EQ(all.at8.size(0), 10);
  const std::vector<float> frames = tensor_values(all.at8.flatten());
  EXPECT_EQ(frames, (std::vector<float>{0, 1, 2, 2, 2, 3, 4, 5, 5, 5}));
  EXPECT_EQ(all.at16.sizes(), (std::vector<int64_t>{10, 2, 1, 1}));
}

// A tiny street student trained 3 steps on one synthetic batch from the teacher's encoder; returns the
// folder holding its weights before (start.safetensors) and after (end.safetensors).
fs::path train_three_steps(const std::string& name, const std::string& encoder_keys) {
  const std::string json = R"({
    "model": {"image_encoder": "espnetv2", "patch_size": 32, "fine_width": 8,
              "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2,
              "head_dec_embed_dim": 32, "head_dec_depth": 1, "head_dec_num_heads": 2,
              "point_dec_out_dim": 32, "camera_dec_out_dim": 16,
              "ar_n_layers": 1, "ar_n_heads": 2, "ar_d_ff": 96, "ar_max_spatial_len": 16,
              "segmentation_num_classes": 7, "motion_channels": 1},
    "encoder_init": ")" + bundled_teacher_path().string() + "\", " + encoder_keys + R"(,
    "input_width": 96, "input_height": 64, "observed": 2, "future": 1, "batch": 1, "threads": 1,
    "stages": [{"name": "all", "steps": 3}], "augment": {"enabled": false},
    "optimizer": {"warmup_steps": 0},
    "data": {"validation_clips": 1, "max_start_frame": 3}})";
  const train::TrainConfig config = train::parse_train_config(json, name);
  const fs::path dir = test::scratch_dir(name);
  train::TrainOptions options;
  options.out = dir / "w.safetensors";
  options.progress = false;
  train::Trainer trainer(config, options);
  trainer.write_weights(dir / "start.safetensors");
  const std::vector<train::TrainSample> batch{train::make_sample_source(config)->train_sample(0, 0)};
  for (int i = 0; i < 3; ++i) trainer.train_step(batch);
  trainer.write_weights(dir / "end.safetensors");
  return dir;
}

// Mean |change| of the encoder's convolution weights between the two files.
double encoder_change(const fs::path& dir) {
  const SafetensorsFile start = SafetensorsFile::open(dir / "start.safetensors"),
                        end = SafetensorsFile::open(dir / "end.safetensors");
  double sum = 0;
  size_t n = 0;
  for (const auto& e : end.tensors()) {
    if (e.name.rfind("encoder.", 0) != 0 || e.name.find("conv.weight") == std::string::npos) continue;
    const std::vector<float> a = file_values(start, e.name), b = file_values(end, e.name);
    for (size_t i = 0; i < a.size(); ++i) sum += std::abs(double(b[i]) - a[i]);
    n += a.size();
  }
  return sum / std::max<size_t>(n, 1);
}

// A trainer configured with encoder_init writes a student whose encoder is the teacher's; frozen,
// training steps leave it exactly so while the rest of the network learns.
TEST(StreetStudent, AFrozenEncoderStaysTheTeachersWhileTheRestLearns) {
  LFG_REQUIRE_FILE(bundled_teacher_path());
  const fs::path dir = train_three_steps("street_frozen", R"("freeze_encoder": true)");
  const SafetensorsFile reference = SafetensorsFile::open(bundled_teacher_path()),
                        start = SafetensorsFile::open(dir / "start.safetensors"),
                        end = SafetensorsFile::open(dir / "end.safetensors");
  int encoder = 0, learned = 0;
  for (const auto& e : end.tensors()) {
    if (e.name.rfind("encoder.", 0) == 0) {
      const std::string key = "base_net." + e.name.substr(8);
      EXPECT_EQ(file_values(start, e.name), file_values(reference, key)) << e.name;
      EXPECT_EQ(file_values(end, e.name), file_values(reference, key)) << e.name;
      ++encoder;
    } else if (file_values(end, e.name) != file_values(start, e.name)) {
      ++learned;
    }
  }
  EXPECT_GT(encoder, 300);
  EXPECT_GT(learned, 20) << "the decoder and heads must learn";
}

// Fine-tuned, the encoder moves at its own fraction of the rate: Adam's steps are about the rate in
// size, so a tenth of the rate moves it about a tenth as far.
TEST(StreetStudent, AFineTunedEncoderLearnsAtItsFractionOfTheRate) {
  LFG_REQUIRE_FILE(bundled_teacher_path());
  const double full = encoder_change(train_three_steps("street_tuned_1", R"("freeze_encoder": false, "encoder_lr_scale": 1.0)"));
  const double tenth = encoder_change(train_three_steps("street_tuned_01", R"("freeze_encoder": false, "encoder_lr_scale": 0.1)"));
  EXPECT_GT(tenth, 0);
  EXPECT_NEAR(tenth / full, 0.1, 0.05) << "full " << full << ", tenth " << tenth;
}

}  // namespace
}  // namespace lfg
