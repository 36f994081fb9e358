#pragma once
// The validation protocol of `lfg4d validate` and of docs/training.md's tables, in one place so that a
// reported figure always means the same measurement:
//  - synthetic: clip i of `clips` has seed first_seed + i and is rendered at 2, 5 or 10 Hz in turn
//    (the trainer's rates), at the size the network takes (the checkpoint's, else the paper's
//    518x294 rule), N + M frames; the model sees the first N (as `lfg4d predict --max-frames N`
//    would read them, through the pipeline's predict stage) and `lfg4d eval` scores all N + M against
//    the ground truth; the report is the mean over clips, with "clips" recording the protocol;
//  - CamVid: the val split (never trained on) in windows of N consecutive labelled frames, every
//    frame an observed frame of exactly one window, each window's future frames scored against the
//    later labels its run has; the checkpoint's own size through the centre crop `predict` uses.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "recon/model/frame_segmenter.h"
#include "recon/model/window_predictor.h"

namespace lfg::pipeline {

struct SyntheticValidation {
  int clips = 12;
  uint64_t first_seed = 2000000;  // the trainer never uses seeds >= 1000000 for training
};

// Throws lfg::Error naming `model_name` when the model predicts no future frames (pi3).
nlohmann::json validate_synthetic(WindowPredictor& model, PredictOptions options, const std::string& model_name,
                                  const SyntheticValidation& protocol);

// {"observed": segmentation json, "future": ..., "frames", "future_frames", "windows", "dir", "view"}.
// TEACHER (may be null): the observed frames' semantics come from it, as with `--semantics teacher`.
nlohmann::json validate_camvid(WindowPredictor& model, PredictOptions options, const std::filesystem::path& dir,
                               FrameSegmenter* teacher = nullptr);

}  // namespace lfg::pipeline
