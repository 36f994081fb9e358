#pragma once
// What `lfg4d view` opens: a scene folder (fuse/run output), a long clip's parts folder (`run` output,
// pipeline/clip_parts.h: one part at a time), a prediction or ground truth .npz, or a video / folder of
// frames (run through the model first). Each is a run of the pipeline
// (pipeline/pipeline.h) up to the splats, on a worker thread (ui/background_job.h).
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pipeline/clip_parts.h"
#include "pipeline/pipeline.h"
#include "recon/clip.h"
#include "recon/prediction.h"
#include "recon/prediction_frames.h"
#include "recon/scene.h"
#include "splat/gaussian.h"
#include "ui/background_job.h"

namespace lfg::ui {

enum class InputKind { SceneFolder, Parts, Prediction, Clip };
// Throws lfg::Error naming PATH when it does not exist or is none of the four.
InputKind classify_input(const std::filesystem::path& path);

struct LoadedScene {
  std::string source;
  Scene4D scene;
  std::optional<Prediction> prediction;  // per-pixel maps for the frame panel, when the input had them
  // A scene folder's prediction.npz (or pred.npz), which the frame panel reads a frame at a time: the
  // whole prediction of a long clip does not fit in memory. Null when the folder has none.
  std::shared_ptr<const PredictionFrames> prediction_file;
  splat::GaussianScene splats;
  // One part of a long clip: the clip's index of parts, their folder, and which part this is. The
  // viewer loads another part when the cursor leaves this one's time. Null for a scene in one piece.
  std::shared_ptr<const pipeline::PartsIndex> parts;
  std::filesystem::path parts_dir;
  int part = -1;
};

// How what the viewer opens becomes a scene: `lfg4d view`'s flags (the same fusion and refinement as
// `lfg4d fuse` and `run`, declared once in app/), the model for clips, and where streaming goes.
struct SceneLoadOptions {
  pipeline::Options pipeline;  // its `last` and output paths are the viewer's: splats, nothing written
  // The model for clips, and the teacher segmenter for `--semantics teacher` (the app wires them, so
  // lfg_ui needs no LibTorch). No model: a clip is an error.
  pipeline::Models models;
  // Where each clip's finished windows are kept (pipeline/cache_location.h), so reopening a clip does
  // not run the model again. Empty: no cache.
  std::filesystem::path cache_root;
  // While a clip is predicted: the scene of the windows finished so far (pipeline::Callbacks::on_partial).
  std::function<void(std::shared_ptr<const LoadedScene>)> on_partial;
  // A clip's decoded frames at the network's size, before the first window (pipeline::Callbacks::on_decoded).
  std::function<void(const Clip& frames)> on_decoded;
};

// Loads PATH into a scene with splats. Throws lfg::Error naming PATH, and Cancelled when PROGRESS is
// cancelled.
LoadedScene load_input(const std::filesystem::path& path, const SceneLoadOptions& options, Progress& progress);

// Part PART of the parts folder DIR that INDEX describes, as a scene folder. Throws lfg::Error naming
// the part's folder, and Cancelled.
LoadedScene load_part(const std::filesystem::path& dir, std::shared_ptr<const pipeline::PartsIndex> index, int part,
                      const SceneLoadOptions& options, Progress& progress);

// A scene that was already fused (tests, synthetic scenes, benchmarks): only the splats are made.
LoadedScene from_scene(Scene4D scene, std::string source);

}  // namespace lfg::ui
