// safetensors reader/writer and the strict loader: every malformed file gives its named error.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "recon/error.h"
#include "recon/model/predictor.h"
#include "recon/model/safetensors.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A file with a hand-written header (for headers the writer would never produce).
fs::path raw_file(const fs::path& dir, const std::string& name, const std::string& header, size_t data_bytes) {
  std::string bytes(8, '\0');
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((header.size() >> (8 * i)) & 0xff);
  bytes += header;
  bytes.append(data_bytes, '\0');
  write_bytes(dir / name, bytes);
  return dir / name;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelSafetensors, RoundTripsF32F16Bf16AndMetadata) {
  const fs::path dir = test::scratch_dir("st_roundtrip");
  const std::vector<float> values{0.0f, 1.0f, -2.5f, 3.140625f, 65504.0f, 1e-5f};
  SafetensorsWriter w;
  w.add("a.f32", {2, 3}, values);
  w.add("b.f16", {6}, values, TensorDtype::F16);
  w.add("c.bf16", {3, 2}, values, TensorDtype::BF16);
  w.set_metadata("config", "{\"x\": 1}");
  w.write(dir / "t.safetensors");

  const auto f = SafetensorsFile::open(dir / "t.safetensors");
  ASSERT_EQ(f.tensors().size(), 3u);
  EXPECT_EQ(f.metadata().at("config"), "{\"x\": 1}");
  EXPECT_EQ(f.at("a.f32").shape, (Shape{2, 3}));
  EXPECT_EQ(f.read_float(f.at("a.f32")), values);
  const auto h = f.read_float(f.at("b.f16"));
  const auto b = f.read_float(f.at("c.bf16"));
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(h[i], values[i], std::abs(values[i]) * 1e-3 + 1e-7) << i;  // half: 11-bit mantissa
    EXPECT_NEAR(b[i], values[i], std::abs(values[i]) * 8e-3) << i;          // bfloat16: 8-bit mantissa
  }
  EXPECT_EQ(h[3], 3.140625f);  // exactly representable in both
  EXPECT_EQ(b[3], 3.140625f);
  EXPECT_EQ(h[4], 65504.0f);
  EXPECT_EQ(f.at("b.f16").dtype, TensorDtype::F16);
}

// PyTorch state_dicts carry BatchNorm's num_batches_tracked as a 0-d int64 (the ESPNetv2 teacher's).
TEST(ModelSafetensors, ReadsI64ScalarsAsFloat) {
  const fs::path dir = test::scratch_dir("st_i64");
  SafetensorsWriter w;
  w.add("bn.num_batches_tracked", {}, std::vector<float>{123456.0f}, TensorDtype::I64);
  w.add("counts", {3}, std::vector<float>{-7.0f, 0.0f, 16777216.0f}, TensorDtype::I64);
  w.write(dir / "i.safetensors");
  const auto f = SafetensorsFile::open(dir / "i.safetensors");
  const TensorEntry& scalar = f.at("bn.num_batches_tracked");
  EXPECT_EQ(scalar.dtype, TensorDtype::I64);
  EXPECT_EQ(scalar.shape, Shape{});
  EXPECT_EQ(scalar.bytes, 8u);
  int64_t raw = 0;
  std::memcpy(&raw, f.data(scalar), 8);
  EXPECT_EQ(raw, 123456);
  EXPECT_EQ(f.read_float(scalar), std::vector<float>{123456.0f});
  EXPECT_EQ(f.read_float(f.at("counts")), (std::vector<float>{-7.0f, 0.0f, 16777216.0f}));
}

TEST(ModelSafetensors, TruncatedFileIsNamed) {
  const fs::path dir = test::scratch_dir("st_truncated");
  SafetensorsWriter w;
  w.add("x", {256}, std::vector<float>(256, 1.0f));
  w.write(dir / "full.safetensors");
  const std::string bytes = read_bytes(dir / "full.safetensors");
  write_bytes(dir / "cut.safetensors", bytes.substr(0, bytes.size() - 100));
  EXPECT_NE(error_of([&] { SafetensorsFile::open(dir / "cut.safetensors"); }).find("truncated file"), std::string::npos);
  write_bytes(dir / "tiny.safetensors", "abc");
  EXPECT_NE(error_of([&] { SafetensorsFile::open(dir / "tiny.safetensors"); }).find("truncated file"), std::string::npos);
}

TEST(ModelSafetensors, HeaderLengthPastTheEndIsNamed) {
  const fs::path dir = test::scratch_dir("st_header");
  std::string bytes(8, '\0');
  bytes[0] = '\x00';
  bytes[4] = '\x01';  // 2^32 bytes of header in a 20-byte file
  bytes += "{\"a\": 1}    ";
  write_bytes(dir / "h.safetensors", bytes);
  const std::string e = error_of([&] { SafetensorsFile::open(dir / "h.safetensors"); });
  EXPECT_NE(e.find("header length 4294967296 exceeds the file size"), std::string::npos) << e;
  EXPECT_NE(e.find("h.safetensors"), std::string::npos) << e;
}

TEST(ModelSafetensors, UnknownDtypeIsNamed) {
  const fs::path dir = test::scratch_dir("st_dtype");
  const auto p = raw_file(dir, "d.safetensors", R"({"w":{"dtype":"I8","shape":[4],"data_offsets":[0,4]}})", 4);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(p); }).find("unknown dtype 'I8' of tensor 'w'"), std::string::npos);
}

TEST(ModelSafetensors, HostileHeadersGiveErrorsNotAllocations) {
  const fs::path dir = test::scratch_dir("st_hostile");
  // An element count that overflows 64 bits, offsets past the data, a size that disagrees with the
  // shape, overlapping tensors, and a header that is not JSON.
  const auto big = raw_file(dir, "big.safetensors",
                            R"({"w":{"dtype":"F32","shape":[4294967296,4294967296,16],"data_offsets":[0,16]}})", 16);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(big); }).find("invalid shape"), std::string::npos);
  const auto past = raw_file(dir, "past.safetensors", R"({"w":{"dtype":"F32","shape":[1000000],"data_offsets":[0,4000000]}})", 16);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(past); }).find("truncated file"), std::string::npos);
  const auto size = raw_file(dir, "size.safetensors", R"({"w":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", 16);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(size); }).find("need 12"), std::string::npos);
  const auto overlap = raw_file(dir, "overlap.safetensors",
                                R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})", 16);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(overlap); }).find("overlap"), std::string::npos);
  const auto junk = raw_file(dir, "junk.safetensors", "{not json", 0);
  EXPECT_NE(error_of([&] { SafetensorsFile::open(junk); }).find("not valid JSON"), std::string::npos);
}

// Rewrites a tiny checkpoint through `edit` (which may drop, add or reshape tensors) and loads it.
std::string load_error_after(const std::string& name, const std::function<void(std::vector<std::pair<std::string, std::vector<float>>>&,
                                                                              std::map<std::string, Shape>&)>& edit) {
  const fs::path dir = test::scratch_dir("st_" + name);
  const auto original = test::write_tiny_model(dir / "tiny.safetensors", false);
  const auto f = SafetensorsFile::open(original);
  std::vector<std::pair<std::string, std::vector<float>>> tensors;
  std::map<std::string, Shape> shapes;
  for (const auto& e : f.tensors()) {
    tensors.push_back({e.name, f.read_float(e)});
    shapes[e.name] = e.shape;
  }
  edit(tensors, shapes);
  SafetensorsWriter w;
  for (const auto& [n, v] : tensors) w.add(n, shapes.at(n), v);
  for (const auto& [k, v] : f.metadata()) w.set_metadata(k, v);
  w.write(dir / "edited.safetensors");
  return error_of([&] { Predictor::load(dir / "edited.safetensors"); });
}

TEST(ModelLoader, TinyCheckpointLoadsStrictly) {
  const fs::path dir = test::scratch_dir("st_ok");
  const Predictor p = Predictor::load(test::write_tiny_model(dir / "tiny.safetensors", true));
  EXPECT_EQ(p.info().config.kind(), "lfg");
  EXPECT_EQ(p.info().config.decoder.depth, 2);
  EXPECT_EQ(p.info().config.ar.heads, 2);
  EXPECT_EQ(p.info().config.segmentation_classes, 7);
}

TEST(ModelLoader, MissingKeyIsNamed) {
  const std::string e = load_error_after("missing", [](auto& tensors, auto&) {
    tensors.erase(std::find_if(tensors.begin(), tensors.end(), [](auto& t) { return t.first == "decoder.1.mlp.fc2.bias"; }));
  });
  EXPECT_NE(e.find("missing keys: decoder.1.mlp.fc2.bias"), std::string::npos) << e;
}

TEST(ModelLoader, UnexpectedKeyIsNamed) {
  const std::string e = load_error_after("extra", [](auto& tensors, auto& shapes) {
    tensors.push_back({"decoder.0.attn.extra_bias", std::vector<float>(4, 0.0f)});
    shapes["decoder.0.attn.extra_bias"] = {4};
  });
  EXPECT_NE(e.find("unexpected keys: decoder.0.attn.extra_bias"), std::string::npos) << e;
}

TEST(ModelLoader, WrongShapeIsNamed) {
  const std::string e = load_error_after("shape", [](auto& tensors, auto& shapes) {
    for (auto& [n, v] : tensors)
      if (n == "decoder.1.mlp.fc1.weight") v.resize(32 * 48);
    shapes["decoder.1.mlp.fc1.weight"] = {48, 32};
  });
  EXPECT_NE(e.find("shape mismatch: decoder.1.mlp.fc1.weight is [48, 32], expected [64, 32]"), std::string::npos) << e;
}

}  // namespace
}  // namespace lfg
