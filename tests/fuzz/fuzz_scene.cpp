// A scene folder: the input is a 4-byte little-endian length N, N bytes of scene.json, then the
// bytes of scene.npz (make_fuzz_seeds writes seeds in this layout from save_scene).
#include <algorithm>

#include "recon/error.h"
#include "recon/fusion/scene_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const size_t json_size = std::min<size_t>(size - 4, data[0] | data[1] << 8 | data[2] << 16 | size_t(data[3]) << 24);
  const auto dir = lfg::fuzz::scratch() / "scene";
  std::filesystem::create_directories(dir);
  lfg::fuzz::write_input(data + 4, json_size, "scene.json", dir);
  lfg::fuzz::write_input(data + 4 + json_size, size - 4 - json_size, "scene.npz", dir);
  try {
    lfg::fusion::load_scene(dir);
  } catch (const lfg::Error&) {
  }
  return 0;
}
