// Ground-truth trajectories for whole-clip scoring: a KITTI poses.txt, a TUM trajectory or a gt.npz,
// told apart by content (recon/metrics/trajectory_io.h).
#include "recon/error.h"
#include "recon/metrics/trajectory_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lfg::metrics::load_ground_truth(lfg::fuzz::write_input(data, size, "truth.txt"));
  } catch (const lfg::Error&) {
  }
  return 0;
}
