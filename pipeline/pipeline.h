#pragma once
// The one composition of lfg4d's stages, for every command and the viewer (COLMAP's controllers are
// the model):
//
//   decode -> predict -> refine -> fuse -> splats -> export
//
// A run starts where its input stands (a clip to decode, frames already decoded, a prediction, a scene
// folder, a scene in memory), runs each later stage at most once, up to Options::last, and returns
// what every stage made. Stages take the libraries' own option structs; the command line and the
// viewer only fill them in (app/, ui/). Progress, cancellation and the partial results of a clip
// still being predicted reach the caller through Callbacks.
//
// This library knows no GL and links no LibTorch: the model comes in as a WindowPredictor
// (recon/model/window_predictor.h), which lfg::Predictor implements and tests may fake.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/progress.h"
#include "recon/clip.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/prediction_error.h"
#include "recon/model/frame_segmenter.h"
#include "recon/model/window_predictor.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction.h"
#include "recon/scene.h"
#include "splat/export_all.h"
#include "splat/gaussian.h"
#include "splat/init_from_scene.h"

namespace lfg::pipeline {

enum class Stage { Decode, Predict, Refine, Fuse, Splats, Export };

// Metres above the road of a dash camera whose height nobody gave: the scene is scaled by it, and says so.
inline constexpr double kAssumedCameraHeight = 1.5;
const char* stage_name(Stage stage);

// Where a run starts. A clip file (or folder of frames) is decoded; frames in memory go straight to
// the model; a prediction is refined and fused; a scene folder is read instead of fused (its
// prediction.npz is not: the viewer reads it a frame at a time, recon/prediction_frames.h); a scene in
// memory gets its splats (unless given) and exports.
struct Input {
  enum class Kind { ClipFile, Frames, Prediction, SceneFolder, Scene };
  Kind kind = Kind::ClipFile;
  std::filesystem::path path;   // ClipFile, SceneFolder
  Clip frames;                  // Frames
  Prediction prediction;        // Prediction
  // Prediction: where its colours come from when it holds no images (a clip, read with
  // Options::decode; `lfg4d fuse --clip`, or the clip.mp4 beside a synthetic gt.npz). Empty: none.
  std::filesystem::path colours;
  std::shared_ptr<const Scene4D> scene;                // Scene (Result::scene stays empty: it is this)
  std::shared_ptr<const splat::GaussianScene> splats;  // Scene: null = made by the splats stage
  std::string source;           // how messages name the input

  static Input clip_file(const std::filesystem::path& path);
  static Input decoded(Clip frames);
  static Input predicted(Prediction prediction, std::string source, std::filesystem::path colours = {});
  static Input scene_folder(const std::filesystem::path& dir);
  static Input fused(std::shared_ptr<const Scene4D> scene, std::string source,
                     std::shared_ptr<const splat::GaussianScene> splats = nullptr);
};

// Where the observed frames' semantics come from: the model's own head, or the teacher segmenter (the
// street segmenter trained on real streets) run on each observed frame. Predicted frames keep the model's.
enum class Semantics { Model, Teacher };
const char* semantics_name(Semantics semantics);  // "model" | "teacher"
Semantics parse_semantics(const std::string& text);  // throws lfg::Error for anything else

// Where the observed frames' depth comes from: the model's, or the road's where the frame shows road,
// vehicles and people (recon/fusion/road_depth.h), set in the predict stage after the semantics.
enum class Depth { Model, Road };
Depth parse_depth(const std::string& text);  // throws lfg::Error for anything else

// Where each window's travel (the size of its camera steps) comes from: the refined poses, or the road
// (recon/fusion/road_travel.h: the flow of the road pixels on the road plane), set in the refine stage.
enum class Travel { Poses, Road };
const char* travel_name(Travel travel);          // "poses" | "road"
Travel parse_travel(const std::string& text);  // throws lfg::Error for anything else

struct Options {
  ClipOptions decode;           // how the clip is read (sampling, frame rate, intrinsics)
  PredictOptions predict;       // window, size, threads, device; cache_dir keeps finished windows
  Semantics semantics = Semantics::Model;  // of the observed frames, set in the predict stage
  Depth depth = Depth::Model;              // of the observed frames, set in the predict stage
  pose::RefineOptions refine;   // a prediction that records a refinement already is not refined again
  // After refinement; a prediction that records "travel" is not changed again. Road by measurement
  // (docs/fusion-and-outputs.md, the camera's travel): kitti-seq1's path in metres 0.65 -> 0.98 of the
  // truth, the highway's 19 -> 180 m of about 220.
  Travel travel = Travel::Road;
  // fuse.camera_height 0: the height the prediction records (a KITTI calib.txt beside the frames: 1.65
  // m), else kAssumedCameraHeight, recorded as an assumption (Scene4D::scale_from).
  fusion::FuseOptions fuse;
  splat::InitOptions splats;
  splat::ExportOptions exports;
  Stage last = Stage::Export;   // the run stops after this stage
  // What is written; empty paths write nothing (the viewer keeps everything in memory).
  std::filesystem::path prediction_file;  // after refinement (`predict`, `run`)
  bool half = false;                      // that file's maps as float16
  std::filesystem::path scene_dir;        // after fusion: scene.json, scene.npz, fusion_report.json;
                                          // after export: the splat files and exports beside them
  // Removes predict.cache_dir once everything is written (`run`: prediction.npz then holds the same
  // windows). Kept otherwise, so a rerun or a reopened clip reuses them.
  bool remove_cache_when_done = false;
};

// What the run made so far, as the viewer shows it while a clip is still predicted.
struct PartialScene {
  Scene4D scene;
  splat::GaussianScene splats;
};

struct Callbacks {
  Progress* progress = nullptr;          // stage, fraction and time left; cancel is checked between stages and windows
  std::function<void(Stage)> on_stage;   // as each stage begins
  // Once, after decoding and before the first window: every sampled frame at the network's input size,
  // cut as the prediction's images will be (the viewer lays out its timeline and shows frames at once).
  std::function<void(const Clip& network_frames)> on_decoded;
  std::function<void(int done, int total)> on_window;  // after each predicted window
  // While a clip is predicted (Rerun's way: show what there is): the scene of the windows finished so
  // far, fused with the model's poses (not refined), after the first window and then at most every
  // kPartialSeconds, or every 4 fusion times when fusing takes longer, so streaming costs the
  // prediction at most a fifth of its time.
  std::function<void(std::shared_ptr<const PartialScene>)> on_partial;
  // Right after fusion, before anything is saved or made from the scene: may change it (a long clip's
  // part is moved into the clip's world, pipeline/clip_parts.h).
  std::function<void(Scene4D&)> on_fused;
};
inline constexpr double kPartialSeconds = 1.0;

struct Timings {
  double decode = 0, predict = 0, refine = 0, fuse = 0, splats = 0, exports = 0;
};

struct Result {
  std::string source;
  Clip clip;                        // as decoded (Decode ran on a clip file, or the frames given)
  bool has_prediction = false;
  Prediction prediction;            // after refinement, when the run had one
  PredictStats predict_stats;
  NetworkView network_view;         // how the clip's frames became the network's input (Predict ran)
  nlohmann::json refinement;        // pose refinement's record (null for ground truth)
  Scene4D scene;                    // fused, or read from the scene folder
  fusion::FuseReport fuse_report;
  fusion::PredictionErrorReport prediction_error;
  splat::GaussianScene splats;
  std::vector<splat::ExportedFile> exports;
  Timings seconds;
};

// The networks a run may need, each asked for only when a stage needs it: the model for the predict
// stage (loaded beside the decoding: on a long clip both take seconds), and the segmenter for
// Semantics::Teacher. Either may be empty when no stage needs it.
using LoadModel = std::function<WindowPredictor&()>;
using LoadSegmenter = std::function<FrameSegmenter&()>;
struct Models {
  Models(LoadModel predictor = {}, LoadSegmenter segmenter = {})
      : predictor(std::move(predictor)), segmenter(std::move(segmenter)) {}
  LoadModel predictor;
  LoadSegmenter segmenter;
};

// Runs INPUT through the stages it needs up to options.last. Throws lfg::Error naming the input or
// file at fault, and Cancelled when callbacks.progress is cancelled (a prediction's finished windows
// stay in its cache). Nothing is written for a stage that fails.
Result run(Input input, const Options& options, const Models& models = {}, const Callbacks& callbacks = {});

// A model (and segmenter) already loaded.
inline LoadModel given(WindowPredictor& model) {
  return [&model]() -> WindowPredictor& { return model; };
}
inline LoadSegmenter given(FrameSegmenter& segmenter) {
  return [&segmenter]() -> FrameSegmenter& { return segmenter; };
}

}  // namespace lfg::pipeline
