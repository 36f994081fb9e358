// The antimatter15 .splat format: record layout, importance order, quantisation bounds, bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <map>
#include <fstream>
#include <random>

#include "recon/error.h"
#include "splat/splat_file.h"
#include "tests/common/test_support.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

std::vector<Gaussian> random_gaussians(size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-20, 20), unit(0, 1), scale(0.001f, 0.5f);
  std::normal_distribution<float> normal;
  std::vector<Gaussian> out(n);
  for (Gaussian& g : out) {
    g.position = {pos(rng), pos(rng), pos(rng)};
    g.scale = {scale(rng), scale(rng), scale(rng)};
    g.rotation = Eigen::Quaternionf(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    g.opacity = unit(rng);
    g.color = {unit(rng), unit(rng), unit(rng)};
  }
  return out;
}

TEST(SplatFile, RecordLayout) {
  Gaussian g;
  g.position = {1, -2, 3};
  g.scale = {0.5f, 0.25f, 2};
  g.color = {1, 0, 0.5f};
  g.opacity = 0.2f;
  g.rotation = Eigen::Quaternionf(0, 1, 0, 0);  // w x y z = 0 1 0 0
  const fs::path path = test::scratch_dir("splat_layout") / "one.splat";
  write_splat_file(path, {g});
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_EQ(bytes.size(), 32u);
  float floats[6];
  std::memcpy(floats, bytes.data(), 24);
  EXPECT_EQ(floats[1], -2.0f);
  EXPECT_EQ(floats[3], 0.5f);  // linear scale
  EXPECT_EQ(floats[5], 2.0f);
  const auto byte = [&](int i) { return static_cast<int>(static_cast<uint8_t>(bytes[static_cast<size_t>(i)])); };
  EXPECT_EQ(byte(24), 255);
  EXPECT_EQ(byte(25), 0);
  EXPECT_EQ(byte(26), 128);  // 127.5 rounds up
  EXPECT_EQ(byte(27), 51);   // 0.2 * 255
  EXPECT_EQ(byte(28), 128);  // w = 0
  EXPECT_EQ(byte(29), 255);  // x = 1: 256 clamped
  EXPECT_EQ(byte(30), 128);
}

TEST(SplatFile, RecordsAreInImportanceOrder) {
  std::vector<Gaussian> in(4);
  // Importance = volume x opacity, exact in binary: 0.125, 0.5, 0.0625, 0.125 (ties keep input order).
  in[0].scale.setConstant(0.5f), in[0].opacity = 1;
  in[1].scale.setConstant(1), in[1].opacity = 0.5f;
  in[2].scale.setConstant(0.5f), in[2].opacity = 0.5f;
  in[3].scale = {1, 0.5f, 0.25f}, in[3].opacity = 1;
  for (size_t i = 0; i < in.size(); ++i) in[i].position.x() = static_cast<float>(i);
  const fs::path path = test::scratch_dir("splat_order") / "order.splat";
  write_splat_file(path, in);
  const std::vector<Gaussian> out = read_splat_file(path);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].position.x(), 1);
  EXPECT_EQ(out[1].position.x(), 0);
  EXPECT_EQ(out[2].position.x(), 3);
  EXPECT_EQ(out[3].position.x(), 2);
}

TEST(SplatFile, RoundTripWithinQuantisation) {
  const std::vector<Gaussian> in = random_gaussians(70000);  // more than one write chunk
  const fs::path path = test::scratch_dir("splat_round_trip") / "splats.splat";
  write_splat_file(path, in);
  EXPECT_EQ(fs::file_size(path), in.size() * 32);
  const std::vector<Gaussian> out = read_splat_file(path);
  ASSERT_EQ(out.size(), in.size());
  // Match records back by position (exact: float32 in the file), the order being the importance order.
  std::map<std::array<float, 3>, const Gaussian*> by_position;
  for (const Gaussian& g : in) by_position[{g.position.x(), g.position.y(), g.position.z()}] = &g;
  float previous_importance = std::numeric_limits<float>::infinity();
  for (const Gaussian& b : out) {
    const auto it = by_position.find({b.position.x(), b.position.y(), b.position.z()});
    ASSERT_NE(it, by_position.end());
    const Gaussian& a = *it->second;
    // Bounds: position and scale exact; colour and opacity within half a step of 1/255; each
    // quaternion component within 1/128 (after renormalising, up to 1.5/128), sign ignored.
    ASSERT_EQ(a.scale, b.scale);
    ASSERT_LE((a.color - b.color).cwiseAbs().maxCoeff(), 0.5f / 255 + 1e-6f);
    ASSERT_LE(std::abs(a.opacity - b.opacity), 0.5f / 255 + 1e-6f);
    const float sign = a.rotation.dot(b.rotation) < 0 ? -1.0f : 1.0f;
    ASSERT_LE((a.rotation.coeffs() - sign * b.rotation.coeffs()).cwiseAbs().maxCoeff(), 1.5f / 128);
    const float importance = splat_importance(a);
    ASSERT_LE(importance, previous_importance);
    previous_importance = importance;
  }
}

TEST(SplatFile, BadFilesGiveNamedErrors) {
  const fs::path dir = test::scratch_dir("splat_bad");
  EXPECT_THROW(read_splat_file(dir / "missing.splat"), Error);
  std::ofstream(dir / "odd.splat", std::ios::binary) << std::string(33, 'x');
  try {
    read_splat_file(dir / "odd.splat");
    ADD_FAILURE() << "33 bytes read as .splat";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("odd.splat: not a .splat file"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "ply.splat", std::ios::binary) << "ply\n" + std::string(60, ' ');
  EXPECT_THROW(read_splat_file(dir / "ply.splat"), Error);
  std::ofstream(dir / "empty.splat", std::ios::binary).close();
  EXPECT_TRUE(read_splat_file(dir / "empty.splat").empty());  // zero records is a valid (empty) scene
}

}  // namespace
}  // namespace lfg::splat
