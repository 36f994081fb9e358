#pragma once
// A batch skips a clip whose output folder records the same fingerprint: the same inputs (every byte of
// the video, or of every file in the folder of frames, its calib.txt and the ground truth beside it),
// the same weights and the same options, by the same lfg4d version.
#include <string>

#include "recon/batch/manifest.h"

namespace lfg::batch {

// `weights` identifies the model (Predictor's ModelInfo::fingerprint), `options` the run options as text.
// Throws lfg::Error naming an input that cannot be read.
std::string clip_fingerprint(const ClipEntry& clip, const std::string& weights, const std::string& options);

}  // namespace lfg::batch
