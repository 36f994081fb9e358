#include "ui/scene_source.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>

#include "pipeline/cache_location.h"
#include "recon/error.h"
#include "recon/prediction_io.h"

namespace lfg::ui {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// A prediction without images takes its colours from a clip beside it (what `lfg4d synth` writes).
fs::path neighbouring_clip(const fs::path& npz) {
  const fs::path clip = npz.parent_path() / "clip.mp4";
  return fs::exists(clip) ? clip : fs::path();
}

LoadedScene loaded(pipeline::Result r) {
  LoadedScene out;
  out.source = std::move(r.source);
  out.scene = std::move(r.scene);
  if (r.has_prediction) out.prediction = std::move(r.prediction);
  out.splats = std::move(r.splats);
  return out;
}

}  // namespace

InputKind classify_input(const fs::path& path) {
  if (!fs::exists(path)) throw file_error(path.string(), "no such file or folder");
  if (fs::is_directory(path)) {
    if (fs::exists(path / "scene.json")) return InputKind::SceneFolder;
    return pipeline::is_parts_folder(path) ? InputKind::Parts : InputKind::Clip;
  }
  if (lower_extension(path) == ".npz") return InputKind::Prediction;
  return InputKind::Clip;  // anything else is handed to the video decoder, which names what is wrong
}

LoadedScene load_input(const fs::path& path, const SceneLoadOptions& options, Progress& progress) {
  pipeline::Options o = options.pipeline;
  o.last = pipeline::Stage::Splats;
  o.prediction_file.clear();
  o.scene_dir.clear();
  pipeline::Callbacks callbacks;
  callbacks.progress = &progress;
  switch (classify_input(path)) {
    case InputKind::SceneFolder: {
      LoadedScene out = loaded(pipeline::run(pipeline::Input::scene_folder(path), o, {}, callbacks));
      for (const char* name : {"prediction.npz", "pred.npz"})
        if (fs::exists(path / name)) {
          out.prediction_file = std::make_shared<const PredictionFrames>(path / name);
          break;
        }
      return out;
    }
    case InputKind::Parts: {
      auto index = std::make_shared<const pipeline::PartsIndex>(pipeline::load_parts_index(path));
      return load_part(path, std::move(index), 0, options, progress);
    }
    case InputKind::Prediction: {
      progress.set(0.01, "reading the prediction");
      o.decode = {};  // the colours' clip: every frame, matched to the prediction's by index
      pipeline::Input input = pipeline::Input::predicted(load_prediction(path), path.string(), neighbouring_clip(path));
      return loaded(pipeline::run(std::move(input), o, {}, callbacks));
    }
    case InputKind::Clip: {
      if (!options.models.predictor) throw file_error(path.string(), "a clip needs a model to run, and none is available");
      if (!options.cache_root.empty()) o.predict.cache_dir = pipeline::predict_cache_dir(path, options.cache_root);
      callbacks.on_decoded = options.on_decoded;
      if (options.on_partial)
        callbacks.on_partial = [&options, source = path.string()](std::shared_ptr<const pipeline::PartialScene> p) {
          auto partial = std::make_shared<LoadedScene>();
          partial->source = source;
          partial->scene = p->scene;
          partial->splats = p->splats;
          options.on_partial(std::move(partial));
        };
      pipeline::Result r = pipeline::run(pipeline::Input::clip_file(path), o, options.models, callbacks);
      spdlog::info("view: {} windows ({} from the cache at {})", r.predict_stats.windows, r.predict_stats.reused,
                   o.predict.cache_dir.string());
      return loaded(std::move(r));
    }
  }
  throw file_error(path.string(), "cannot open");
}

LoadedScene load_part(const fs::path& dir, std::shared_ptr<const pipeline::PartsIndex> index, int part,
                      const SceneLoadOptions& options, Progress& progress) {
  const fs::path folder = dir / index->parts.at(static_cast<size_t>(part)).dir;
  if (classify_input(folder) != InputKind::SceneFolder) throw file_error(folder.string(), "holds no scene.json");
  LoadedScene out = load_input(folder, options, progress);
  out.parts = std::move(index);
  out.parts_dir = dir;
  out.part = part;
  return out;
}

LoadedScene from_scene(Scene4D scene, std::string source) {
  LoadedScene out;
  out.scene = std::move(scene);
  out.source = std::move(source);
  pipeline::Options o;
  o.last = pipeline::Stage::Splats;
  // The scene is lent to the run, not copied: `out` outlives it.
  const std::shared_ptr<const Scene4D> lent(std::shared_ptr<const Scene4D>(), &out.scene);
  out.splats = pipeline::run(pipeline::Input::fused(lent, out.source), o).splats;
  return out;
}

}  // namespace lfg::ui
