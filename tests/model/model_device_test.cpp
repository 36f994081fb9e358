// --device names as the commands resolve them: cpu, cuda and auto, with CUDA refused in one sentence
// where this LibTorch has none or sees no GPU, and auto falling back to the CPU there.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "recon/model/device.h"
#include "recon/model/predictor.h"

namespace lfg {
namespace {

std::string error_of(const std::string& name) {
  try {
    resolve_device(name);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelDevice, ResolvesCpuAndRefusesUnknownNames) {
  EXPECT_EQ(resolve_device("cpu"), Device::Cpu);
  EXPECT_EQ(error_of("gpu"), "--device gpu: not one of cpu, cuda, auto");
  EXPECT_STREQ(device_name(Device::Cuda), "cuda");
}

TEST(ModelDevice, CudaNeedsAGpuAndAutoFallsBackToTheCpu) {
  if (!cuda_built()) {
    EXPECT_NE(error_of("cuda").find("--device cuda: this build's LibTorch"), std::string::npos) << error_of("cuda");
    EXPECT_NE(error_of("cuda").find("has no CUDA"), std::string::npos);
    EXPECT_EQ(resolve_device("auto"), Device::Cpu);
  } else if (cuda_device_count() == 0) {
    EXPECT_NE(error_of("cuda").find("sees no GPU"), std::string::npos) << error_of("cuda");
    EXPECT_EQ(resolve_device("auto"), Device::Cpu);
  } else {
    EXPECT_EQ(resolve_device("cuda"), Device::Cuda);
    EXPECT_EQ(resolve_device("auto"), Device::Cuda);
  }
}

TEST(ModelDevice, TheTrunkRunsInBfloat16OnCudaOnly) {
  PredictOptions o;
  EXPECT_FALSE(o.bf16_trunk());
  o.device = Device::Cuda;
  EXPECT_TRUE(o.bf16_trunk());
  o.device = Device::Cpu;
  o.bf16 = true;
  EXPECT_TRUE(o.bf16_trunk());
}

}  // namespace
}  // namespace lfg
