// A single .npy array: the header parser (dict literal, dtype, shape) and the size checks.
#include "recon/error.h"
#include "recon/npz.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const lfg::NpyArray a = lfg::read_npy(lfg::fuzz::write_input(data, size, "input.npy"));
    volatile size_t n = a.values<float>().size();
    (void)n;
  } catch (const lfg::Error&) {
  }
  return 0;
}
