// The antimatter15 .splat reader (32-byte records).
#include "recon/error.h"
#include "splat/splat_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lfg::splat::read_splat_file(lfg::fuzz::write_input(data, size, "input.splat"));
  } catch (const lfg::Error&) {
  }
  return 0;
}
