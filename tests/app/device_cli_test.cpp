// `--device cpu|cuda|auto` on every command that runs the network: on a LibTorch without CUDA (as
// `lfg4d doctor` reports it) `--device cuda` fails in one line before any work; without a GPU, cpu
// gives the same prediction, byte for byte, as auto (the default). That these are today's numbers
// is the parity tests' part (tests/model/model_parity_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "recon/bundled_model.h"
#include "tests/common/test_support.h"

namespace {
namespace fs = std::filesystem;
using lfg::test::lfg4d_binary;
using lfg::test::run_command;

bool build_has_cuda() {
  std::string out;
  EXPECT_EQ(run_command(lfg4d_binary().string() + " doctor", &out), 0) << out;
  return out.find("CUDA:          not in this LibTorch build") == std::string::npos;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(DeviceCli, CudaOnACpuBuildFailsInOneLineOnEveryCommand) {
  if (build_has_cuda()) GTEST_SKIP() << "this LibTorch has CUDA: --device cuda is tested by tools/gpu-check.sh";
  const fs::path dir = lfg::test::scratch_dir("device_cuda");
  std::ofstream(dir / "config.json") << "{}";
  const std::string in = (dir / "absent.mp4").string(), out = (dir / "out").string();
  for (const std::string& args : std::vector<std::string>{
           "predict --model m.safetensors --input " + in + " --out " + out + ".npz", "run " + in + " --out " + out,
        "view " + in + " --screenshot " + out + ".png", "bench model", "validate",
        "train --config " + (dir / "config.json").string() + " --out " + out + ".safetensors"}) {
    SCOPED_TRACE(args);
    std::string text;
    EXPECT_EQ(run_command(lfg4d_binary().string() + " " + args + " --device cuda", &text), 1) << text;
    EXPECT_EQ(text.rfind("lfg4d: error: --device cuda: this build's LibTorch ", 0), 0u) << text;
    EXPECT_NE(text.find("use --device cpu or auto"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << "one line: " << text;
  }
  EXPECT_FALSE(fs::exists(out + ".npz"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(DeviceCli, UnknownDeviceIsBadUsage) {
  EXPECT_EQ(run_command(lfg4d_binary().string() + " bench model --device tpu"), 2);
}

// No flag is --device auto, which is the CPU on a build without CUDA.
TEST(DeviceCli, CpuPredictsExactlyWhatAutoPredictsWithoutAGpu) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path dir = lfg::test::scratch_dir("device_cpu_auto");
  std::string text;
  const std::string predict = lfg4d_binary().string() + " predict --no-cache --pose-refine off --model " +
                              lfg::bundled_model_path().string() + " --input " +
                              lfg::test::synthetic_clip(dir, 5, 3).string();
  ASSERT_EQ(run_command(predict + " --out " + (dir / "auto.npz").string(), &text), 0) << text;
  if (text.find(" on the cuda ") != std::string::npos) GTEST_SKIP() << "auto is the GPU here: " << text;
  EXPECT_NE(text.find(" on the cpu "), std::string::npos) << text;
  ASSERT_EQ(run_command(predict + " --device cpu --out " + (dir / "cpu.npz").string(), &text), 0) << text;
  const std::string from_auto = read_bytes(dir / "auto.npz");
  EXPECT_GT(from_auto.size(), 10000u);
  EXPECT_EQ(read_bytes(dir / "cpu.npz"), from_auto);
}

}  // namespace
