// tools/gpu-check.sh as far as a machine without a GPU can take it: the GPU path's commands in a dry
// run (the wheel's LibTorch, the unpacked .deb prefix), and the CPU path for real, whose table must
// list every check as passing.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/common/test_support.h"

namespace {
namespace fs = std::filesystem;
using lfg::test::run_command;

const std::string kScript = std::string("bash ") + LFG_SOURCE_DIR + "/tools/gpu-check.sh";

TEST(GpuCheckScript, DryRunShowsTheBuildAgainstTheWheelsLibTorchAndTheUnpackedDebs) {
  const fs::path dir = lfg::test::scratch_dir("gpu_check_dry");
  fs::create_directories(dir / "debs");
  std::ofstream(dir / "debs" / "libfoo-dev_1_amd64.deb") << "";
  const fs::path build = dir / "build";
  std::string out;
  ASSERT_EQ(run_command(kScript + " --dry-run --debs " + (dir / "debs").string() + " --build " + build.string() +
                            " --out " + (dir / "out").string(),
                        &out),
            0)
      << out;
  const std::string prefix = (build / "prefix").string();
  for (const std::string& line : std::vector<std::string>{
           "+ dpkg-deb -x " + (dir / "debs" / "libfoo-dev_1_amd64.deb").string() + " " + prefix,
        " -G Ninja -DCMAKE_BUILD_TYPE=Release -DLFG_TORCH=official ",
        " -DCMAKE_PREFIX_PATH=TORCH_PREFIX\\;" + prefix + "/usr",
        "+ cmake --build " + build.string() + " --target lfg4d test_model test_train train_worker",
        "+ env LFG_TEST_DEVICE=cuda ", "bench model --full --device cuda", " --device cuda -q"})
    EXPECT_NE(out.find(line), std::string::npos) << "missing: " << line << "\n" << out;
  EXPECT_NE(out.find("parity fixtures                        cuda   dry-run"), std::string::npos) << out;
}

TEST(GpuCheckScript, CpuPathPrintsOneTableOfPassingChecks) {
  LFG_REQUIRE_FILE(lfg::test::shared_dir() / "fixtures" / "pi3-tiny" / "model.safetensors");
  const fs::path dir = lfg::test::scratch_dir("gpu_check_cpu");
  std::string out;
  EXPECT_EQ(run_command(kScript + " --cpu --build " + std::string(LFG_BINARY_DIR) + " --shared " +
                            lfg::test::shared_dir().string() + " --out " + dir.string(),
                        &out),
            0)
      << out;
  for (const char* check : {"doctor", "parity fixtures", "bench model (small, 224x126)", "train 2 steps (lfg-small)",
                            "distributed, 2 ranks (Gloo)"}) {
    const size_t at = out.find(std::string("\n") + check + " ");
    ASSERT_NE(at, std::string::npos) << check << "\n" << out;
    const std::string line = out.substr(at + 1, out.find('\n', at + 1) - at - 1);
    EXPECT_NE(line.find(" cpu    ok "), std::string::npos) << line;
  }
  EXPECT_NE(out.find("CUDA: not in this LibTorch build"), std::string::npos) << out;
}

}  // namespace
