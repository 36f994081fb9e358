// .npz archives (stored, deflated, ZIP64 members) and the arrays in them: read_npz, then every
// array converted to numbers as a reader would.
#include "recon/error.h"
#include "recon/npz.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    for (const auto& [name, array] : lfg::read_npz(lfg::fuzz::write_input(data, size, "input.npz"))) {
      try {
        volatile size_t n = array.values<double>().size();
        (void)n;
      } catch (const lfg::Error&) {  // a dtype with no numeric conversion ('|b1' converts; none other fails)
      }
    }
  } catch (const lfg::Error&) {
  }
  return 0;
}
