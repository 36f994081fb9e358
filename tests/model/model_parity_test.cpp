// Numerical parity with the reference PyTorch implementation on the tiny random-weight fixtures
// (../shared/fixtures/{pi3,lfg}-tiny): every output and every recorded intermediate must satisfy
// max|ours - ref| <= 1e-5 * max|ref| (the fixtures' stated tolerance, 5-10x float32 noise).
// LFG_TEST_DEVICE=cuda (tools/gpu-check.sh) runs them on the GPU in float32 without TF32, where
// other kernels sum in other orders: 1e-4 there, a bound not yet measured on a GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <fstream>

#include "recon/model/device.h"
#include "recon/model/predictor.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

struct Comparison {
  double max_error = 0, max_ref = 0;
};

Comparison compare(const NpyArray& ours, const NpyArray& ref) {
  EXPECT_EQ(ours.shape, ref.shape);
  Comparison c;
  const auto a = ours.values<float>(), b = ref.values<float>();
  if (a.size() != b.size()) return {1e30, 1};
  for (size_t i = 0; i < a.size(); ++i) {
    c.max_ref = std::max(c.max_ref, static_cast<double>(std::abs(b[i])));
    const double e = std::abs(static_cast<double>(a[i]) - b[i]);
    c.max_error = std::isfinite(e) ? std::max(c.max_error, e) : 1e30;
  }
  return c;
}

Device test_device() {
  const char* name = std::getenv("LFG_TEST_DEVICE");
  return resolve_device(name ? name : "cpu");  // a cuda request where there is none fails the test
}

// A fixture's folder, manifest and model (../shared/fixtures/NAME).
struct Fixture {
  fs::path dir;
  nlohmann::json manifest;
  Predictor predictor;
  int future = 0;
  NpyArray reference(const std::string& group, const std::string& key) const {
    return read_npy(dir / manifest[group][key]["file"].get<std::string>());
  }
};

Fixture load_fixture(const std::string& name) {
  const fs::path dir = test::shared_dir() / "fixtures" / name;
  std::ifstream manifest_file(dir / "manifest.json");
  nlohmann::json manifest = nlohmann::json::parse(manifest_file);
  const int future = manifest["config"].value("n_future_frames", 0);
  return {dir, std::move(manifest), Predictor::load(dir / "model.safetensors"), future};
}

// Runs the fixture through our network and checks every output and intermediate of the manifest.
void check_fixture(const std::string& name, bool kv_cache) {
  LFG_REQUIRE_FILE(test::shared_dir() / "fixtures" / name / "model.safetensors");
  Fixture f = load_fixture(name);
  const Device device = test_device();
  const double tolerance = device == Device::Cuda ? 1e-4 : 1e-5;
  const auto ours = f.predictor.run_arrays(read_npy(f.dir / "input.npy"), f.future, kv_cache, true, device);
  int checked = 0;
  for (const char* group : {"outputs", "intermediates"})
    for (const auto& item : f.manifest[group].items()) {
      const std::string& key = item.key();
      SCOPED_TRACE(name + " " + key);
      const auto it = ours.find(key);
      ASSERT_NE(it, ours.end()) << "no output named " << key;
      const Comparison c = compare(it->second, f.reference(group, key));
      std::printf("  %-10s %-26s max|err| %.3g  max|ref| %.3g  ratio %.2e (%s)\n", name.c_str(), key.c_str(),
                  c.max_error, c.max_ref, c.max_error / c.max_ref, device_name(device));
      EXPECT_LE(c.max_error, tolerance * c.max_ref);
      ++checked;
    }
  EXPECT_GE(checked, 10);
}

TEST(ModelParity, Pi3TinyMatchesReference) { check_fixture("pi3-tiny", true); }
TEST(ModelParity, LfgTinyMatchesReference) { check_fixture("lfg-tiny", false); }
// The rollout with a key/value cache equals the reference's recompute-everything rollout.
TEST(ModelParity, LfgTinyWithKvCacheMatchesReference) { check_fixture("lfg-tiny", true); }

// `--bf16` (the trunk in bfloat16, the heads in float32) on the same fixtures: its error is stated
// (printed) and bounded. bfloat16 keeps 8 significant bits (0.4 %), and the error grows through the
// blocks of these random weights; measured on this CPU (AVX512-BF16): at most 2.3e-2 (points), so
// the bound is 5e-2.
void check_bf16(const std::string& name) {
  LFG_REQUIRE_FILE(test::shared_dir() / "fixtures" / name / "model.safetensors");
  Fixture f = load_fixture(name);
  const auto ours = f.predictor.run_arrays(read_npy(f.dir / "input.npy"), f.future, true, false, Device::Cpu, true);
  for (const char* key : {"local_points", "points", "camera_poses", "conf"}) {
    SCOPED_TRACE(name + " " + key);
    ASSERT_TRUE(f.manifest["outputs"].contains(key));
    const Comparison c = compare(ours.at(key), f.reference("outputs", key));
    std::printf("  %-10s %-14s bf16 trunk: max|err| %.3g  max|ref| %.3g  ratio %.2e\n", name.c_str(), key, c.max_error,
                c.max_ref, c.max_error / c.max_ref);
    EXPECT_GT(c.max_error, 0) << "it ran in float32";
    EXPECT_LE(c.max_error, 5e-2 * c.max_ref);
  }
}

TEST(ModelParity, Pi3TinyBf16TrunkErrorIsBounded) { check_bf16("pi3-tiny"); }
TEST(ModelParity, LfgTinyBf16TrunkErrorIsBounded) { check_bf16("lfg-tiny"); }

}  // namespace
}  // namespace lfg
