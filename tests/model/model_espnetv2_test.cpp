// ESPNetv2 (the Cityscapes street segmenter) against its authors' reference forward: the fixtures of
// ../shared/teachers/espnetv2-cityscapes/fixtures (index.json lists the cases). Every case's logits
// and, where the case has it, the encoder's level-3 output must agree within 1e-4 of the case's
// largest |value| (the teacher README's tolerance). The loader is strict about keys and shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/error.h"
#include "recon/model/safetensors.h"
#include "recon/model/street_segmenter.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

constexpr double kTolerance = 1e-4;

fs::path teacher_dir() { return test::shared_dir() / "teachers" / "espnetv2-cityscapes"; }
fs::path teacher_weights() { return teacher_dir() / "espnetv2-s2.0-cityscapes.safetensors"; }

struct Comparison {
  double max_error = 0, max_ref = 0;
};

// ours [B, C, H, W] subsampled every `stride` rows and columns against ref [B, C, H/stride, W/stride].
Comparison compare(const NpyArray& ours, const NpyArray& ref, int stride) {
  EXPECT_EQ(ours.shape.size(), 4u);
  EXPECT_EQ(ref.shape.size(), 4u);
  if (ours.shape.size() != 4 || ref.shape.size() != 4) return {1e30, 1};
  const int64_t planes = ours.shape[0] * ours.shape[1], h = ours.shape[2], w = ours.shape[3];
  const int64_t rh = ref.shape[2], rw = ref.shape[3];
  EXPECT_EQ(ref.shape[0] * ref.shape[1], planes);
  EXPECT_EQ(rh, (h + stride - 1) / stride);
  EXPECT_EQ(rw, (w + stride - 1) / stride);
  const auto a = ours.values<float>(), b = ref.values<float>();
  if (static_cast<int64_t>(b.size()) != planes * rh * rw) return {1e30, 1};
  Comparison c;
  for (int64_t p = 0; p < planes; ++p)
    for (int64_t y = 0; y < rh; ++y)
      for (int64_t x = 0; x < rw; ++x) {
        const double r = b[(p * rh + y) * rw + x], o = a[(p * h + y * stride) * w + x * stride];
        c.max_ref = std::max(c.max_ref, std::abs(r));
        const double e = std::abs(o - r);
        c.max_error = std::isfinite(e) ? std::max(c.max_error, e) : 1e30;
      }
  return c;
}

TEST(EspNetV2Parity, EveryFixtureWithin1e4OfTheLargestValue) {
  LFG_REQUIRE_FILE(teacher_weights());
  const fs::path fixtures = teacher_dir() / "fixtures";
  std::ifstream index_file(fixtures / "index.json");
  const nlohmann::json index = nlohmann::json::parse(index_file);
  const StreetSegmenter segmenter = StreetSegmenter::load(teacher_weights());
  int cases = 0, l3_cases = 0;
  for (const auto& c : index["cases"]) {
    const std::string stem = fs::path(c["frame"].get<std::string>()).stem().string() + "_" +
                             std::to_string(c["size"][0].get<int>()) + "x" + std::to_string(c["size"][1].get<int>());
    SCOPED_TRACE(stem);
    const NpyArray input = read_npy(fixtures / (stem + "_input.npy"));
    EXPECT_EQ(input.shape, (std::vector<int64_t>{1, 3, c["size"][1].get<int>(), c["size"][0].get<int>()}));
    const auto ours = segmenter.run_arrays(input);
    EXPECT_EQ(ours.at("logits").shape, c["logits_shape"].get<std::vector<int64_t>>());

    const Comparison logits = compare(ours.at("logits"), read_npy(fixtures / (stem + "_logits.npy")), c["logits_stride"]);
    // The scale is the largest |logit| of the whole output (index.json), also where the file is subsampled.
    const double largest = c["max_abs_logit"].get<double>();
    EXPECT_LE(logits.max_ref, largest + 1e-4);
    std::printf("  %-32s logits max|err| %.3g  largest|logit| %.3g  ratio %.2e\n", stem.c_str(), logits.max_error,
                largest, logits.max_error / largest);
    EXPECT_LE(logits.max_error, kTolerance * largest);
    if (!c["l3_shape"].is_null()) {
      EXPECT_EQ(ours.at("level3").shape, c["l3_shape"].get<std::vector<int64_t>>());
      const Comparison l3 = compare(ours.at("level3"), read_npy(fixtures / (stem + "_l3.npy")), 1);
      std::printf("  %-32s level3 max|err| %.3g  max|ref| %.3g  ratio %.2e\n", stem.c_str(), l3.max_error, l3.max_ref,
                  l3.max_error / l3.max_ref);
      EXPECT_LE(l3.max_error, kTolerance * l3.max_ref);
      ++l3_cases;
    }
    ++cases;
  }
  EXPECT_EQ(cases, 4);
  EXPECT_EQ(l3_cases, 3);
}

TEST(EspNetV2Parity, EncoderLevelsHaveTheDocumentedStridesAndWidths) {
  LFG_REQUIRE_FILE(teacher_weights());
  const StreetSegmenter segmenter = StreetSegmenter::load(teacher_weights());
  NpyArray images{npy_dtype<float>(), {1, 3, 64, 96}, {}};
  images.data.assign(static_cast<size_t>(images.count()) * sizeof(float), 0);
  const auto out = segmenter.run_arrays(images);
  EXPECT_EQ(out.at("level1").shape, (std::vector<int64_t>{1, 32, 32, 48}));
  EXPECT_EQ(out.at("level2").shape, (std::vector<int64_t>{1, 128, 16, 24}));
  EXPECT_EQ(out.at("level3").shape, (std::vector<int64_t>{1, 256, 8, 12}));
  EXPECT_EQ(out.at("level4").shape, (std::vector<int64_t>{1, 512, 4, 6}));
  EXPECT_EQ(out.at("logits").shape, (std::vector<int64_t>{1, 20, 64, 96}));
}

TEST(EspNetV2Parity, ASizeNotAMultipleOf16IsAnErrorNamingTheWeights) {
  LFG_REQUIRE_FILE(teacher_weights());
  const StreetSegmenter segmenter = StreetSegmenter::load(teacher_weights());
  const cv::Mat frame(120, 200, CV_8UC3, cv::Scalar(90, 90, 90));
  const std::string message =
      test::expect_file_error([&] { segmenter.segment(frame, {200, 120}); }, teacher_weights().string());
  EXPECT_NE(message.find("200x120"), std::string::npos) << message;
}

// The teacher's tensors rewritten with one key left out, one renamed and one reshaped: the loader
// names each of them in one error about the file.
TEST(EspNetV2Load, MissingUnexpectedAndReshapedKeysAreNamed) {
  LFG_REQUIRE_FILE(teacher_weights());
  const SafetensorsFile original = SafetensorsFile::open(teacher_weights());
  const std::string dropped = "bu_dec_l4.merge_layer.3.bias", renamed = "base_net.level1.act.weight",
                    reshaped = "merge_enc_dec_l4.wt_layer.1.weight";
  SafetensorsWriter writer;
  for (const TensorEntry& e : original.tensors()) {
    if (e.name == dropped) continue;
    std::vector<float> values = original.read_float(e);
    Shape shape = e.shape;
    if (e.name == reshaped) shape = {static_cast<int64_t>(values.size())};
    writer.add(e.name == renamed ? "base_net.level1.prelu.weight" : e.name, shape, values, e.dtype);
  }
  const fs::path bad = test::scratch_dir("espnet_keys") / "bad.safetensors";
  writer.write(bad);
  std::string message;
  try {
    StreetSegmenter::load(bad);
  } catch (const Error& e) {
    message = e.what();
  }
  // One line about the file (longer than clean_file_message's 300 characters: it lists every key).
  EXPECT_EQ(message.rfind(bad.string() + ": ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const std::string& name : {dropped, renamed, reshaped, std::string("base_net.level1.prelu.weight")})
    EXPECT_NE(message.find(name), std::string::npos) << name << " in " << message;
}

TEST(EspNetV2Load, ANonSafetensorsFileIsNamed) {
  const fs::path bad = test::scratch_dir("espnet_junk") / "junk.safetensors";
  std::ofstream(bad) << "not weights";
  test::expect_file_error([&] { StreetSegmenter::load(bad); }, bad.string());
}

}  // namespace
}  // namespace lfg
