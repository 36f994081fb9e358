// The INRIA 3DGS PLY reader (header parser, property table, record size checks).
#include "recon/error.h"
#include "splat/ply_3dgs.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lfg::splat::read_3dgs_ply(lfg::fuzz::write_input(data, size, "input.ply"));
  } catch (const lfg::Error&) {
  }
  return 0;
}
