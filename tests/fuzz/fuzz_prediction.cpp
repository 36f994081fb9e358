// A prediction .npz as `lfg4d predict` writes it, and so each window file of its cache
// (OUT.cache/window_NNNNN.npz is read back through the same load_prediction).
#include "recon/error.h"
#include "recon/prediction_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const lfg::Prediction p = lfg::load_prediction(lfg::fuzz::write_input(data, size, "window_00000.npz"));
    volatile int windows = p.num_windows();
    (void)windows;
  } catch (const lfg::Error&) {
  }
  return 0;
}
