#pragma once
// Writing a synthetic clip to disk as `lfg4d synth` does: DIR/clip.mp4 (H.264), DIR/gt.npz
// (save_prediction's arrays) and, on request, DIR/frames/000000.png ... Every file is written under
// a temporary name and renamed when complete, so a failure leaves no partial output.
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "recon/synth/world.h"

namespace lfg {

struct SynthOutputPaths {
  std::filesystem::path video, ground_truth, frames;  // frames is empty without PNGs
};

SynthOutputPaths write_synthetic_clip(const SynthClip& clip, double hz, const std::filesystem::path& dir, bool png);

}  // namespace lfg
