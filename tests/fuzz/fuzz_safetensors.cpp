// safetensors weights: the header and tensor table, the architecture read from them, the strict
// tensor-set check, and the float conversion of every tensor (as load_net does, without LibTorch).
#include "recon/error.h"
#include "recon/model/model_config.h"
#include "recon/model/safetensors.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const lfg::SafetensorsFile file = lfg::SafetensorsFile::open(lfg::fuzz::write_input(data, size, "input.safetensors"));
    for (const auto& t : file.tensors()) {
      volatile size_t n = file.read_float(t).size();
      (void)n;
    }
    const lfg::ModelConfig config = lfg::infer_model_config(file);
    lfg::check_tensor_set(file, lfg::expected_tensors(config));
  } catch (const lfg::Error&) {
  }
  return 0;
}
