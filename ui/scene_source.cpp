#include "ui/scene_source.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>

#include "recon/clip.h"
#include "recon/error.h"
#include "recon/fusion/clip_colours.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/scene_io.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction_io.h"
#include "splat/init_from_scene.h"

namespace lfg::ui {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void check_cancel(const Progress& progress) {
  if (progress.cancelled()) throw Cancelled();
}

// A prediction without images takes its colours from a clip beside it (what `lfg4d synth` writes).
void attach_neighbouring_clip(Prediction& prediction, const fs::path& npz) {
  const bool has_images = std::all_of(prediction.frames.begin(), prediction.frames.end(),
                                      [](const PredictedFrame& f) { return !f.image.empty(); });
  if (has_images) return;
  const fs::path clip = npz.parent_path() / "clip.mp4";
  if (fs::exists(clip)) fusion::attach_clip_images(prediction, load_clip(clip));
}

LoadedScene fuse_and_splat(Prediction prediction, std::string source, const SceneLoadOptions& options,
                           Progress& progress) {
  progress.set(0.8, "fusing windows");
  LoadedScene out;
  pose::refine_poses_once(prediction, options.refine);
  out.scene = fusion::fuse_prediction(prediction, options.fuse);
  out.prediction = std::move(prediction);
  check_cancel(progress);
  progress.set(0.9, "initialising splats");
  out.splats = splat::init_from_scene(out.scene);
  out.source = std::move(source);
  progress.set(1.0, "done");
  return out;
}

// Streams the windows predicted so far to options.on_partial (see SceneLoadOptions).
PartialPrediction streamer(const SceneLoadOptions& options, const std::string& source) {
  if (!options.on_partial) return {};
  using Clock = std::chrono::steady_clock;
  struct Pace {
    bool first = true;
    Clock::time_point last;
    double gap = kStreamSeconds;  // grows with the fusion's cost, so fusing takes at most 1/4 of the time
  };
  auto pace = std::make_shared<Pace>();
  return [&options, source, pace](const Prediction& so_far) {
    const auto now = Clock::now();
    if (!pace->first && std::chrono::duration<double>(now - pace->last).count() < pace->gap) return;
    pace->first = false;
    try {
      auto partial = std::make_shared<LoadedScene>();
      partial->scene = fusion::fuse_prediction(so_far, options.fuse);
      partial->splats = splat::init_from_scene(partial->scene);
      partial->source = source;
      options.on_partial(std::move(partial));
    } catch (const Error& e) {  // windows that do not chain yet: the next call may
      spdlog::debug("{}: no partial scene yet: {}", source, e.what());
    }
    pace->last = Clock::now();
    pace->gap = std::max(kStreamSeconds, 4 * std::chrono::duration<double>(pace->last - now).count());
  };
}

}  // namespace

InputKind classify_input(const fs::path& path) {
  if (!fs::exists(path)) throw file_error(path.string(), "no such file or folder");
  if (fs::is_directory(path)) return fs::exists(path / "scene.json") ? InputKind::SceneFolder : InputKind::Clip;
  if (lower_extension(path) == ".npz") return InputKind::Prediction;
  return InputKind::Clip;  // anything else is handed to the video decoder, which names what is wrong
}

LoadedScene load_input(const fs::path& path, const PredictClip& predict, const SceneLoadOptions& options,
                       Progress& progress) {
  switch (classify_input(path)) {
    case InputKind::SceneFolder: {
      progress.set(0.05, "reading the scene folder");
      LoadedScene out;
      out.scene = fusion::load_scene(path);
      check_cancel(progress);
      for (const char* name : {"prediction.npz", "pred.npz"})
        if (fs::exists(path / name)) {
          progress.set(0.4, "reading the prediction");
          out.prediction = load_prediction(path / name);
          break;
        }
      check_cancel(progress);
      progress.set(0.7, "initialising splats");
      out.splats = splat::init_from_scene(out.scene);
      out.source = path.string();
      progress.set(1.0, "done");
      return out;
    }
    case InputKind::Prediction: {
      progress.set(0.05, "reading the prediction");
      Prediction prediction = load_prediction(path);
      attach_neighbouring_clip(prediction, path);
      check_cancel(progress);
      return fuse_and_splat(std::move(prediction), path.string(), options, progress);
    }
    case InputKind::Clip: {
      if (!predict) throw file_error(path.string(), "a clip needs a model to run, and none is available");
      Prediction prediction = predict(path, progress, streamer(options, path.string()), options.on_decoded);
      check_cancel(progress);
      return fuse_and_splat(std::move(prediction), path.string(), options, progress);
    }
  }
  throw file_error(path.string(), "cannot open");
}

LoadedScene from_scene(Scene4D scene, std::string source) {
  LoadedScene out;
  out.scene = std::move(scene);
  out.splats = splat::init_from_scene(out.scene);
  out.source = std::move(source);
  return out;
}

}  // namespace lfg::ui
