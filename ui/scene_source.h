#pragma once
// What `lfg4d view` opens: a scene folder (fuse/run output), a prediction or ground truth .npz, or a
// video / folder of frames (run through the model first). Everything here runs on a worker thread
// (ui/background_job.h): loading, inference, fusion and splat initialisation.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "recon/clip.h"
#include "recon/fusion/fuse.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction.h"
#include "recon/scene.h"
#include "splat/gaussian.h"
#include "ui/background_job.h"

namespace lfg::ui {

enum class InputKind { SceneFolder, Prediction, Clip };
// Throws lfg::Error naming PATH when it does not exist or is none of the three.
InputKind classify_input(const std::filesystem::path& path);

struct LoadedScene {
  std::string source;
  Scene4D scene;
  std::optional<Prediction> prediction;  // per-pixel maps for the frame panel, when the input had them
  splat::GaussianScene splats;
};

// The prediction so far while a clip is predicted: every finished window's frames, after each window.
using PartialPrediction = std::function<void(const Prediction& so_far)>;
// The clip as the model will see it, once, as soon as it is decoded and before the first window: every
// sampled frame as RGB at the model's input size (cut as the prediction's images will be), with its
// frame index and time. The first window takes seconds and a long clip minutes; with these the viewer
// lays out the whole timeline and shows the frames at once (Rerun shows what it has).
using DecodedClip = std::function<void(const Clip& frames)>;
// Runs the model over a clip (the app provides it, so lfg_ui needs no LibTorch); reports progress and
// honours cancellation through PROGRESS, hands DECODED (when set) the decoded frames and SO_FAR (when
// set) each window's result. Expected to reuse its cache of finished windows.
using PredictClip = std::function<Prediction(const std::filesystem::path& clip, Progress& progress,
                                             const PartialPrediction& so_far, const DecodedClip& decoded)>;

// How a prediction or clip is turned into a scene: `lfg4d fuse`'s options, which `lfg4d view` takes on its
// command line too (app/fuse_pipeline.h declares them once).
struct SceneLoadOptions {
  fusion::FuseOptions fuse;
  pose::RefineOptions refine;  // for a prediction that records no refinement yet
  // Streaming, as Rerun does: while a clip is predicted, the scene of the windows finished so far
  // (fused with the model's poses, not refined; no per-pixel maps), after the first window and then
  // at most every kStreamSeconds, or every 4 fusion times when fusing takes longer (so streaming
  // costs the prediction at most a fifth of its time). Unset: only the finished scene.
  std::function<void(std::shared_ptr<const LoadedScene>)> on_partial;
  // A clip's decoded frames, before the first window (see DecodedClip). Unset: not reported.
  DecodedClip on_decoded;
};
inline constexpr double kStreamSeconds = 1.0;

// Loads PATH into a scene with splats. A clip needs PREDICT (throws lfg::Error when it is empty).
// Throws Cancelled when PROGRESS is cancelled between stages.
LoadedScene load_input(const std::filesystem::path& path, const PredictClip& predict, const SceneLoadOptions& options,
                       Progress& progress);

// A scene that was already fused (tests, synthetic scenes): only the splats are initialised.
LoadedScene from_scene(Scene4D scene, std::string source);

}  // namespace lfg::ui
