// The compact and standard splat files (SPZ, SOG, glTF KHR_gaussian_splatting): what each stores
// byte for byte where the format fixes it, what comes back within each format's quantisation, and
// one-line errors for files that are not what they claim.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/error.h"
#include "recon/file_read.h"
#include "recon/zip_archive.h"
#include "splat/gltf_splats.h"
#include "splat/sog_file.h"
#include "splat/spz_file.h"
#include "splat/webp_image.h"
#include "tests/common/test_support.h"
#include "tests/splat/random_gaussians.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;
using test::random_gaussians;

// The angle of the rotation between A and B (atan2, which unlike acos of the dot product keeps its
// precision for tiny angles).
float angle_deg(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
  const Eigen::Quaterniond d = a.cast<double>().normalized().conjugate() * b.cast<double>().normalized();
  return static_cast<float>(2 * std::atan2(d.vec().norm(), std::abs(d.w())) * 180 / M_PI);
}

std::vector<uint8_t> gunzip_all(const fs::path& path) {
  const std::vector<uint8_t> in = read_file_bytes(path);
  z_stream zs{};
  inflateInit2(&zs, 15 + 16);
  std::vector<uint8_t> out(64 << 20);
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = static_cast<uInt>(in.size());
  zs.next_out = out.data();
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(inflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  inflateEnd(&zs);
  return out;
}

TEST(SplatSpz, HeaderAndFirstSplatAreSpzVersion3InThePlyAxes) {
  Gaussian g;
  g.position = {1, 2, -3};
  g.scale = {std::exp(-2.0f), std::exp(0.0f), std::exp(1.0f)};
  g.opacity = 0.6f;
  g.color = {0.5f, 0.5f + 0.15f * kShC0 / 0.15f, 0.5f};  // SH DC 0 and 1
  const fs::path path = test::scratch_dir("spz_layout") / "one.spz";
  write_spz(path, {g});
  const std::vector<uint8_t> raw = gunzip_all(path);
  ASSERT_EQ(raw.size(), 16u + 9 + 1 + 3 + 3 + 4);
  uint32_t magic, version, count;
  std::memcpy(&magic, &raw[0], 4);
  std::memcpy(&version, &raw[4], 4);
  std::memcpy(&count, &raw[8], 4);
  EXPECT_EQ(magic, 0x5053474eu);
  EXPECT_EQ(version, 3u);
  EXPECT_EQ(count, 1u);
  EXPECT_EQ(raw[12], 0);   // SH degree
  EXPECT_EQ(raw[13], 21);  // fractional bits: 3 * 2^21 < 2^23 <= 3 * 2^22
  const auto fixed = [&](int axis) {
    int32_t v = raw[16 + 3 * axis] | (raw[17 + 3 * axis] << 8) | (raw[18 + 3 * axis] << 16);
    return (v & 0x800000 ? v - (1 << 24) : v) / double(1 << 21);
  };
  EXPECT_EQ(fixed(0), 1);  // as in splats_static.ply, unturned
  EXPECT_EQ(fixed(1), 2);
  EXPECT_EQ(fixed(2), -3);
  EXPECT_EQ(raw[25], 153);                           // alpha: 0.6 * 255
  EXPECT_EQ(raw[26], 128);                           // colour: (0 * 0.15 + 0.5) * 255, rounded
  EXPECT_EQ(raw[27], std::lround(0.65 * 255));       // (1 * 0.15 + 0.5) * 255
  EXPECT_EQ(raw[29], 128);                           // scale: (-2 + 10) * 16
  EXPECT_EQ(raw[30], 160);                           // (0 + 10) * 16
  EXPECT_EQ(raw[31], 176);                           // (1 + 10) * 16
  uint32_t rotation;
  std::memcpy(&rotation, &raw[32], 4);
  EXPECT_EQ(rotation >> 30, 3u);  // the identity, (x, y, z, w) = (0, 0, 0, 1): w largest, the rest 0
  EXPECT_EQ(rotation & 0x3fffffffu, 0u);
}

TEST(SplatSpz, RoundTripIsWithinTheFormatsSteps) {
  const std::vector<Gaussian> in = random_gaussians(5000, 3);
  const fs::path path = test::scratch_dir("spz_round_trip") / "splats.spz";
  write_spz(path, in);
  const std::vector<Gaussian> out = read_spz(path);
  ASSERT_EQ(out.size(), in.size());
  const double step = std::ldexp(1.0, -17);  // |x| < 50 < 2^6: 23 - 6 fractional bits
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_LE((out[i].position - in[i].position).cwiseAbs().maxCoeff(), step / 2 + 1e-6) << i;
    EXPECT_NEAR(out[i].opacity, in[i].opacity, 0.5 / 255 + 1e-6);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(std::log(out[i].scale[a]), std::log(in[i].scale[a]), 1.0 / 32 + 1e-4);
      // A colour step is 1/255 of the DC range 1/0.15, i.e. C0 / (0.15 * 255) of colour.
      EXPECT_NEAR(out[i].color[a], in[i].color[a], 0.5 * kShC0 / (0.15 * 255) + 1e-5);
    }
    EXPECT_LT(angle_deg(out[i].rotation, in[i].rotation), 0.5f) << i;
  }
}

TEST(SplatSpz, RefusesWhatIsNotSpzInOneLine) {
  const fs::path dir = test::scratch_dir("spz_bad");
  std::ofstream(dir / "text.spz") << "not gzip at all";
  test::expect_file_error([&] { read_spz(dir / "text.spz"); }, (dir / "text.spz").string());
  write_spz(dir / "good.spz", random_gaussians(100, 4));
  const std::vector<uint8_t> good = read_file_bytes(dir / "good.spz");
  std::ofstream(dir / "cut.spz", std::ios::binary).write(reinterpret_cast<const char*>(good.data()), good.size() / 2);
  test::expect_file_error([&] { read_spz(dir / "cut.spz"); }, (dir / "cut.spz").string());
  Gaussian far;
  far.position = {1e7f, 0, 0};
  test::expect_file_error([&] { write_spz(dir / "far.spz", {far}); }, (dir / "far.spz").string());
  EXPECT_FALSE(fs::exists(dir / "far.spz"));
}

TEST(SplatSog, CodebookOfFewValuesIsExactAndOfManyIsFine) {
  const Codebook few = quantize_256({3, 1, 2, 1});
  ASSERT_EQ(few.centroids.size(), 256u);
  EXPECT_EQ(few.centroids[0], 1);
  EXPECT_EQ(few.centroids[2], 3);
  EXPECT_EQ(few.labels, (std::vector<uint8_t>{2, 0, 1, 0}));
  std::vector<float> uniform(100000);
  for (size_t i = 0; i < uniform.size(); ++i) uniform[i] = static_cast<float>(i) / uniform.size();
  const Codebook many = quantize_256(uniform);
  float worst = 0;
  for (size_t i = 0; i < uniform.size(); ++i) worst = std::max(worst, std::abs(many.centroids[many.labels[i]] - uniform[i]));
  EXPECT_LT(worst, 1.2f / 512);  // k-means on a uniform range: cells of about 1/256, error half of that
}

TEST(SplatSog, BundleHoldsMetaAndImagesOfTheDocumentedSize) {
  const std::vector<Gaussian> in = random_gaussians(1000, 5);
  const fs::path path = test::scratch_dir("sog_bundle") / "splats.sog";
  write_sog(path, in);
  std::map<std::string, std::vector<uint8_t>> members;
  read_zip(path, "a .sog file", [&](const std::string& name, std::vector<uint8_t>&& bytes) { members[name] = bytes; });
  ASSERT_TRUE(members.count("meta.json"));
  const nlohmann::json meta = nlohmann::json::parse(members["meta.json"].begin(), members["meta.json"].end());
  EXPECT_EQ(meta["version"], 2);
  EXPECT_EQ(meta["count"], 1000);
  EXPECT_EQ(meta["scales"]["codebook"].size(), 256u);
  EXPECT_EQ(meta["sh0"]["codebook"].size(), 256u);
  for (const char* image : {"means_l.webp", "means_u.webp", "quats.webp", "scales.webp", "sh0.webp"}) {
    ASSERT_TRUE(members.count(image)) << image;
    EXPECT_EQ(std::string(members[image].begin() + 8, members[image].begin() + 12), "WEBP");
    // 1000 splats: W = ceil(sqrt(1000) / 4) * 4 = 32, H = ceil(1000 / 32 / 4) * 4 = 32.
    const RgbaImage decoded = decode_webp(members[image].data(), members[image].size(), image);
    EXPECT_EQ(decoded.width, 32) << image;
    EXPECT_EQ(decoded.height, 32) << image;
  }
  EXPECT_EQ(meta["means"]["mins"].size(), 3u);
  const float x_max = meta["means"]["maxs"][0];
  float largest = -INFINITY;
  for (const Gaussian& g : in) largest = std::max(largest, g.position.x());
  EXPECT_FLOAT_EQ(x_max, std::log(largest + 1));  // maxs are of sign(x) ln(|x| + 1)
}

TEST(SplatSog, RoundTripKeepsEverySplatInMortonOrder) {
  const std::vector<Gaussian> in = random_gaussians(3000, 6);
  const fs::path dir = test::scratch_dir("sog_round_trip");
  write_sog(dir / "splats.sog", in);
  fs::create_directories(dir / "folder");
  write_sog(dir / "folder" / "meta.json", in);
  for (const fs::path& path : {dir / "splats.sog", dir / "folder" / "meta.json"}) {
    const std::vector<Gaussian> out = read_sog(path);
    ASSERT_EQ(out.size(), in.size());
    // Morton order: match each splat back to its nearest input centre; every input used once.
    std::vector<int> used(in.size(), 0);
    for (const Gaussian& o : out) {
      size_t best = 0;
      for (size_t i = 1; i < in.size(); ++i)
        if ((in[i].position - o.position).squaredNorm() < (in[best].position - o.position).squaredNorm()) best = i;
      ++used[best];
      const Gaussian& g = in[best];
      // 16 bits over ln(51) * 2 of companded range: at |x| = 50 a step is 51 * 2 ln 51 / 65535.
      EXPECT_LT((o.position - g.position).cwiseAbs().maxCoeff(), 0.5 * 51 * 2 * std::log(51) / 65535 + 1e-4);
      EXPECT_NEAR(o.opacity, g.opacity, 0.5 / 255 + 1e-6);
      EXPECT_LT(angle_deg(o.rotation, g.rotation), 1.5f);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(std::log(o.scale[a]), std::log(g.scale[a]), 0.05);    // 256 codes over 8 log units
        EXPECT_NEAR(o.color[a], g.color[a], 0.01);
      }
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), static_cast<long>(in.size())) << path;
  }
}

TEST(SplatSog, RefusesWhatIsNotSogInOneLine) {
  const fs::path dir = test::scratch_dir("sog_bad");
  std::ofstream(dir / "text.sog") << "not a zip";
  test::expect_file_error([&] { read_sog(dir / "text.sog"); }, (dir / "text.sog").string());
  std::ofstream(dir / "meta.json") << R"({"version": 2, "count": 10})";
  test::expect_file_error([&] { read_sog(dir / "meta.json"); }, (dir / "meta.json").string());
}

TEST(SplatGltf, FileIsAKhrGaussianSplattingPointPrimitiveInYUpAxes) {
  Gaussian g;
  g.position = {1, 2, 3};
  g.scale = {0.1f, 0.2f, 0.3f};
  g.opacity = 0.25f;
  g.color = {1, 0.5f, 0};
  const fs::path path = test::scratch_dir("gltf_layout") / "one.glb";
  write_gltf_splats(path, {g});
  const std::vector<uint8_t> file = read_file_bytes(path);
  ASSERT_GE(file.size(), 28u);
  EXPECT_EQ(std::string(file.begin(), file.begin() + 4), "glTF");
  uint32_t json_size;
  std::memcpy(&json_size, &file[12], 4);
  EXPECT_EQ(json_size % 4, 0u);
  const nlohmann::json gltf = nlohmann::json::parse(file.begin() + 20, file.begin() + 20 + json_size);
  EXPECT_EQ(gltf["extensionsUsed"], nlohmann::json({"KHR_gaussian_splatting"}));
  const auto& primitive = gltf["meshes"][0]["primitives"][0];
  EXPECT_EQ(primitive["mode"], 0);
  EXPECT_EQ(primitive["extensions"]["KHR_gaussian_splatting"]["kernel"], "ellipse");
  EXPECT_EQ(primitive["extensions"]["KHR_gaussian_splatting"]["colorSpace"], "srgb_rec709_display");
  for (const char* name : {"POSITION", "COLOR_0", "KHR_gaussian_splatting:ROTATION", "KHR_gaussian_splatting:SCALE",
                           "KHR_gaussian_splatting:OPACITY", "KHR_gaussian_splatting:SH_DEGREE_0_COEF_0"})
    EXPECT_TRUE(primitive["attributes"].contains(name)) << name;
  const auto& position = gltf["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(position["min"], nlohmann::json({1.0, -2.0, -3.0}));  // turned 180 degrees about x, as scene.glb
  const size_t bin = 20 + json_size + 8;
  const auto value = [&](const char* name, int k) {
    const auto& accessor = gltf["accessors"][primitive["attributes"][name].get<int>()];
    const size_t at = bin + gltf["bufferViews"][accessor["bufferView"].get<int>()]["byteOffset"].get<size_t>() + 4 * k;
    float v;
    std::memcpy(&v, &file[at], 4);
    return v;
  };
  EXPECT_FLOAT_EQ(value("KHR_gaussian_splatting:SCALE", 2), 0.3f);   // linear, not log
  EXPECT_FLOAT_EQ(value("KHR_gaussian_splatting:OPACITY", 0), 0.25f);  // not a logit
  EXPECT_FLOAT_EQ(value("KHR_gaussian_splatting:ROTATION", 0), 1);   // identity turned about x: x y z w = 1 0 0 0
  EXPECT_FLOAT_EQ(value("KHR_gaussian_splatting:SH_DEGREE_0_COEF_0", 0), 0.5f / kShC0);
}

TEST(SplatGltf, RoundTripIsExact) {
  const std::vector<Gaussian> in = random_gaussians(2000, 7);
  const fs::path path = test::scratch_dir("gltf_round_trip") / "splats.glb";
  write_gltf_splats(path, in);
  const std::vector<Gaussian> out = read_gltf_splats(path);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].position, in[i].position);  // the turn negates, exactly
    EXPECT_LT(angle_deg(out[i].rotation, in[i].rotation), 1e-3f);
    EXPECT_EQ(out[i].scale, in[i].scale);
    EXPECT_EQ(out[i].opacity, in[i].opacity);
    EXPECT_LT((out[i].color - in[i].color).cwiseAbs().maxCoeff(), 1e-6f);
  }
  std::ofstream(path.parent_path() / "text.glb") << "not glTF";
  test::expect_file_error([&] { read_gltf_splats(path.parent_path() / "text.glb"); }, (path.parent_path() / "text.glb").string());
}

}  // namespace
}  // namespace lfg::splat
