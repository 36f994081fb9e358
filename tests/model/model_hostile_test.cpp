// Hostile checkpoints (issue 17): head counts of 0 and a 0x0 patch divided by zero (SIGFPE); NaN
// weights and absurd metadata reached LibTorch and came back as 26- and 30-line backtraces. Each
// must be one lfg::Error naming the file, at load time.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <thread>

#include "recon/model/predictor.h"
#include "recon/model/runtime_info.h"
#include "recon/model/safetensors.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;
using test::expect_file_error;

fs::path tiny_with(const std::string& name, void (*change)(ModelConfig&)) {
  ModelConfig c = test::tiny_config(true);
  change(c);
  const fs::path path = test::scratch_dir("model_hostile_" + name) / "m.safetensors";
  write_random_weights(path, c, 3);
  return path;
}

TEST(ModelHostile, ZeroHeadsAndAnEmptyPatchAreRefusedAtLoad) {
  const fs::path enc = tiny_with("enc_heads", [](ModelConfig& c) { c.encoder.heads = 0; });
  const fs::path ar = tiny_with("ar_heads", [](ModelConfig& c) { c.ar.heads = 0; });
  const fs::path patch = tiny_with("patch", [](ModelConfig& c) { c.patch = 0; });
  for (const fs::path& path : {enc, ar, patch}) {
    SCOPED_TRACE(path.string());
    expect_file_error([&] { Predictor::load(path); }, path.string());
  }
}

TEST(ModelHostile, AbsurdMetadataIsRefusedAtLoad) {
  const fs::path size = tiny_with("input", [](ModelConfig& c) { c.input_width = 1 << 30, c.input_height = 14; });
  const fs::path future = tiny_with("future", [](ModelConfig& c) { c.future_frames = 1 << 30; });
  for (const fs::path& path : {size, future}) {
    SCOPED_TRACE(path.string());
    expect_file_error([&] { Predictor::load(path); }, path.string());
  }
}

TEST(ModelHostile, NonFiniteWeightsAreNamedAtLoad) {
  const fs::path path = test::write_tiny_model(test::scratch_dir("model_hostile_nan") / "m.safetensors", true);
  const size_t offset = SafetensorsFile::open(path).at("decoder.1.mlp.fc1.weight").offset;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset + 40));
  f.write(reinterpret_cast<const char*>(&nan), 4);
  f.close();
  const std::string m = expect_file_error([&] { Predictor::load(path); }, path.string());
  EXPECT_NE(m.find("decoder.1.mlp.fc1.weight"), std::string::npos) << m;
}

TEST(ModelHostile, ThreadCountIsCappedAtTheMachine) {
  // `predict --threads 10000` started thousands of threads.
  const int before = torch_runtime_info().intra_op_threads;
  configure_torch_cpu(10000);
  EXPECT_EQ(torch_runtime_info().intra_op_threads, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  configure_torch_cpu(before);
}

}  // namespace
}  // namespace lfg
