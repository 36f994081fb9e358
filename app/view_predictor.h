#pragma once
// The viewer's background inference: the model run over a clip for `lfg4d view`, reporting progress
// and honouring cancel through ui::Progress, with a per-clip cache of finished windows
// (recon/model/cache_location.h) so reopening a clip does not run the model again. The decoded frames
// go to the viewer at the network's size as soon as the clip and the weights are read, before the
// first window (ui::DecodedClip). Torch-free
// (recon/model/predictor.h); linked into lfg4d and into the viewer's tests.
#include <filesystem>
#include <functional>

#include "recon/model/predictor.h"
#include "ui/scene_source.h"

namespace lfg::app {

struct ViewPredictorOptions {
  std::filesystem::path model;       // .safetensors weights
  ClipOptions clip{10};              // how the clip is read: sampling rate (10 Hz), frame rate of a folder
  // The model's options (app/model_flags.h: window, threads, bf16, device); the aspect and the cache
  // folder are set here from `clip_aspect` and `cache_root`.
  PredictOptions predict;
  AspectMode clip_aspect = AspectMode::Crop;  // frames of another aspect than the network's
  std::filesystem::path cache_root;  // where per-clip caches go
  pose::RefineOptions refine;  // --pose-refine, --depth-prior (app/fuse_pipeline.h)
  // Called after each run with what was computed and what came from the cache (tests, logging).
  std::function<void(const PredictStats&)> on_finished;
};

ui::PredictClip make_view_predictor(ViewPredictorOptions options);

}  // namespace lfg::app
