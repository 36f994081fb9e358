// Batch manifests (recon/batch/manifest.h): lines of clip paths relative to the manifest's folder. That
// folder holds one clip of each kind and an earlier batch's output, so inputs that name them
// (the seeds do) get past the existence checks into the clip, ground-truth and output-folder logic.
#include <fstream>

#include "recon/batch/manifest.h"
#include "recon/error.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

void touch(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << "x";
}

const std::filesystem::path& clips_folder() {
  static const std::filesystem::path dir = [] {
    const auto d = lfg::fuzz::scratch();
    touch(d / "bare.mp4");
    touch(d / "frames" / "000000.png");
    touch(d / "synth" / "clip.mp4");
    touch(d / "synth" / "gt.npz");
    touch(d / "kitti" / "image_l" / "000000.png");
    touch(d / "kitti" / "poses.txt");
    touch(d / "out" / "batch_summary.json");
    touch(d / "out" / "frames" / "figure.png");
    touch(d / "out" / "frames" / "batch_clip.json");
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lfg::batch::read_manifest(lfg::fuzz::write_input(data, size, "manifest.txt", clips_folder()));
  } catch (const lfg::Error&) {
  }
  return 0;
}
