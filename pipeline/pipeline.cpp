#include "pipeline/pipeline.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <map>
#include <opencv2/core/utility.hpp>

#include "pipeline/fusion_report.h"
#include "pipeline/partial_pace.h"
#include "recon/atomic_file.h"
#include "recon/disk_usage.h"
#include "recon/error.h"
#include "recon/fusion/clip_colours.h"
#include "recon/fusion/road_depth.h"
#include "recon/fusion/road_travel.h"
#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"

namespace lfg::pipeline {
namespace fs = std::filesystem;

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::Decode: return "decode";
    case Stage::Predict: return "predict";
    case Stage::Refine: return "refine";
    case Stage::Fuse: return "fuse";
    case Stage::Splats: return "splats";
    case Stage::Export: return "export";
  }
  return "?";
}

const char* semantics_name(Semantics semantics) { return semantics == Semantics::Teacher ? "teacher" : "model"; }

Semantics parse_semantics(const std::string& text) {
  if (text == "model") return Semantics::Model;
  if (text == "teacher") return Semantics::Teacher;
  throw Error("unknown semantics source '" + text + "' (expected model or teacher)");
}

Depth parse_depth(const std::string& text) {
  if (text == "model") return Depth::Model;
  if (text == "road") return Depth::Road;
  throw Error("unknown depth source '" + text + "' (expected model or road)");
}

const char* travel_name(Travel travel) { return travel == Travel::Road ? "road" : "poses"; }

Travel parse_travel(const std::string& text) {
  if (text == "poses") return Travel::Poses;
  if (text == "road") return Travel::Road;
  throw Error("unknown travel source '" + text + "' (expected poses or road)");
}

Input Input::clip_file(const fs::path& path) {
  Input in;
  in.kind = Kind::ClipFile;
  in.path = path;
  in.source = path.string();
  return in;
}

Input Input::decoded(Clip frames) {
  Input in;
  in.kind = Kind::Frames;
  in.source = frames.source;
  in.frames = std::move(frames);
  return in;
}

Input Input::predicted(Prediction prediction, std::string source, fs::path colours) {
  Input in;
  in.kind = Kind::Prediction;
  in.prediction = std::move(prediction);
  in.source = std::move(source);
  in.colours = std::move(colours);
  return in;
}

Input Input::scene_folder(const fs::path& dir) {
  Input in;
  in.kind = Kind::SceneFolder;
  in.path = dir;
  in.source = dir.string();
  return in;
}

Input Input::fused(std::shared_ptr<const Scene4D> scene, std::string source,
                   std::shared_ptr<const splat::GaussianScene> splats) {
  Input in;
  in.kind = Kind::Scene;
  in.scene = std::move(scene);
  in.splats = std::move(splats);
  in.source = std::move(source);
  return in;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The stage each kind of input enters at.
Stage first_stage(Input::Kind kind) {
  switch (kind) {
    case Input::Kind::ClipFile: return Stage::Decode;
    case Input::Kind::Frames: return Stage::Predict;
    case Input::Kind::Prediction: return Stage::Decode;  // colours from a clip, when it has none
    case Input::Kind::SceneFolder: return Stage::Decode;
    case Input::Kind::Scene: return Stage::Splats;
  }
  return Stage::Decode;
}

// One run's state: what it was given, what its stages made so far.
class Run {
 public:
  Run(Input input, const Options& options, const Models& models, const Callbacks& callbacks)
      : in_(std::move(input)), o_(options), load_model_(models.predictor), load_segmenter_(models.segmenter), cb_(callbacks) {
    result_.source = in_.source;
  }

  Result execute() {
    // The weights load while the clip decodes: on a long clip both take a while.
    if (in_.kind == Input::Kind::ClipFile && o_.last >= Stage::Predict && load_model_)
      model_ = std::async(std::launch::async, [this]() -> WindowPredictor* { return &load_model_(); });
    const Stage first = first_stage(in_.kind);
    // A scene folder was fused already, and a prediction has no clip to predict.
    auto runs = [&](Stage s) {
      if (s < first || s > o_.last) return false;
      if (in_.kind == Input::Kind::SceneFolder) return s == Stage::Decode || s == Stage::Splats;
      if (in_.kind == Input::Kind::Prediction) return s != Stage::Predict;
      if (in_.kind == Input::Kind::Scene) return s == Stage::Export || !in_.splats;
      return true;
    };
    if (runs(Stage::Decode)) timed(Stage::Decode, result_.seconds.decode, 0.01, "reading " + in_.source, [&] { decode(); });
    if (in_.kind == Input::Kind::Frames) result_.clip = std::move(in_.frames);
    if (runs(Stage::Predict)) timed(Stage::Predict, result_.seconds.predict, 0.02, "loading the model", [&] { predict(); });
    if (in_.kind == Input::Kind::Prediction) {
      result_.prediction = std::move(in_.prediction);
      result_.has_prediction = true;
    }
    if (runs(Stage::Refine)) timed(Stage::Refine, result_.seconds.refine, 0.76, "refining the cameras", [&] { refine(); });
    if (runs(Stage::Fuse)) timed(Stage::Fuse, result_.seconds.fuse, 0.8, "fusing windows", [&] { fuse(); });
    if (runs(Stage::Splats)) timed(Stage::Splats, result_.seconds.splats, 0.9, "initialising splats", [&] { make_splats(); });
    if (runs(Stage::Export)) timed(Stage::Export, result_.seconds.exports, 0.95, "writing exports", [&] { write_exports(); });
    if (o_.remove_cache_when_done && !o_.predict.cache_dir.empty()) {
      std::error_code ignored;
      fs::remove_all(o_.predict.cache_dir, ignored);
    }
    if (cb_.progress) cb_.progress->set(1.0, "done");
    return std::move(result_);
  }

 private:
  template <typename Body>
  void timed(Stage stage, double& seconds, double fraction, const std::string& what, const Body& body) {
    check_cancel();
    if (cb_.on_stage) cb_.on_stage(stage);
    if (cb_.progress) cb_.progress->set(fraction, what);
    const auto start = Clock::now();
    body();
    seconds = seconds_since(start);
  }

  void check_cancel() const {
    if (cb_.progress && cb_.progress->cancelled()) throw Cancelled();
  }

  void decode() {
    switch (in_.kind) {
      case Input::Kind::ClipFile:
        result_.clip = load_clip(in_.path, o_.decode);
        break;
      case Input::Kind::Prediction: {
        Prediction& p = in_.prediction;
        const bool has_images =
            std::all_of(p.frames.begin(), p.frames.end(), [](const PredictedFrame& f) { return !f.image.empty(); });
        if (has_images) break;
        if (in_.colours.empty()) {
          spdlog::warn("{}: no images in the prediction and no clip to take colours from: points are grey", in_.source);
          break;
        }
        if (const int missing = fusion::attach_clip_images(p, load_clip(in_.colours, o_.decode)); missing > 0)
          spdlog::warn("{}: {} of {} frames have no matching clip frame and stay grey", in_.colours.string(), missing,
                       p.frames.size());
        break;
      }
      case Input::Kind::SceneFolder:
        result_.scene = fusion::load_scene(in_.path);
        break;
      case Input::Kind::Frames:
      case Input::Kind::Scene:
        break;
    }
  }

  WindowPredictor& model() {
    if (!model_.valid()) {
      if (!load_model_) throw file_error(in_.source, "a clip needs a model to run, and none is available");
      return load_model_();
    }
    return *model_.get();
  }

  // The clip's frames as the network sees them (its crop or pad, resized): the images its prediction carries.
  static Clip network_frames(const Clip& clip, const NetworkView& view) {
    Clip out = clip;
    cv::parallel_for_(cv::Range(0, static_cast<int>(out.size())), [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i) out.frames[i] = view.apply(clip.frames[i]);
    });
    if (clip.intrinsics.valid()) out.intrinsics = view.to_network(clip.intrinsics);
    return out;
  }

  void predict() {
    WindowPredictor& m = model();
    const Clip& clip = result_.clip;
    if (clip.frames.empty()) throw file_error(in_.source, "clip holds no frames");
    const NetworkView& view = result_.network_view = m.network_view(clip.width(), clip.height(), o_.predict);
    if (view.kind != NetworkView::Kind::Whole)
      spdlog::info("{}x{} frames {} to {}x{} at ({}, {}) for the {}x{} network input", clip.width(), clip.height(),
                   view.kind == NetworkView::Kind::Crop ? "centre-cropped" : "padded", view.region.width,
                   view.region.height, view.region.x, view.region.y, view.width, view.height);
    if (cb_.on_decoded) cb_.on_decoded(network_frames(clip, view));
    check_cancel();
    if (cb_.progress) {
      cb_.progress->set(0.05, "running the model");
      cb_.progress->measure_from();  // the time left comes from the windows the model finishes
    }
    std::atomic<bool> never{false};
    std::atomic<bool>& cancel = cb_.progress ? cb_.progress->cancel_flag() : never;
    PredictedSoFar so_far;
    if (cb_.on_partial) so_far = [this](const Prediction& p) { stream_partial(p); };
    result_.prediction = m.predict(
        clip, o_.predict,
        [&](int done, int total) {
          if (cb_.progress) {
            cb_.progress->set(0.05 + 0.7 * done / std::max(1, total),
                              "window " + std::to_string(done) + " of " + std::to_string(total));
          }
          if (cb_.on_window) cb_.on_window(done, total);
        },
        &cancel, &result_.predict_stats, so_far);
    if (result_.predict_stats.cancelled) throw Cancelled();
    result_.has_prediction = true;
    if (o_.semantics == Semantics::Teacher) teacher_semantics();
    if (o_.depth == Depth::Road) road_depth();
  }

  void road_depth() {
    const fusion::RoadDepthReport r = fusion::apply_road_depth(result_.prediction);
    if (r.frames == 0) throw file_error(in_.source, "--depth road needs semantics, and the prediction has none");
    spdlog::info("road depth: {} of {} observed frames show a road plane; {} road and {} vehicle and person pixels "
                 "take its depth",
                 r.frames_with_road, r.frames, r.road_pixels, r.object_pixels);
  }

  // The observed frames' semantics from the teacher segmenter, once per source frame (windows share
  // frames), on the network's view of the source frame at the segmenter's own size.
  void teacher_semantics() {
    if (!load_segmenter_) throw file_error(in_.source, "--semantics teacher needs a segmenter, and none is available");
    FrameSegmenter& segmenter = load_segmenter_();
    NetworkView view = result_.network_view;
    const InputSize size = segmenter.input_size();
    if (size.width > 0) {
      view.width = size.width;
      view.height = size.height;
    }
    Prediction& p = result_.prediction;
    std::map<int, std::vector<PredictedFrame*>> by_index;
    for (PredictedFrame& f : p.frames)
      if (!f.is_future) by_index[f.frame_index].push_back(&f);
    std::map<int, size_t> clip_index;
    for (size_t k = 0; k < result_.clip.size(); ++k) clip_index[result_.clip.frame_index[k]] = k;
    int done = 0;
    for (auto& [index, frames] : by_index) {
      check_cancel();
      if (cb_.progress)
        cb_.progress->set(0.75, "teacher semantics, frame " + std::to_string(++done) + " of " + std::to_string(by_index.size()));
      const auto source = clip_index.find(index);
      const PredictedFrame& first = *frames.front();
      const cv::Mat image = size.width > 0 && source != clip_index.end()
                                ? view.apply(result_.clip.frames[source->second])
                                : cv::Mat(p.height, p.width, CV_8UC3, const_cast<uint8_t*>(first.image.data()));
      std::vector<float> semantics = segmenter.probabilities(image, p.width, p.height);
      for (size_t k = 1; k < frames.size(); ++k) frames[k]->semantics = semantics;
      frames.front()->semantics = std::move(semantics);
    }
    nlohmann::json options = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
    if (!options.is_object()) options = nlohmann::json::object();
    options["semantics"] = semantics_name(o_.semantics);  // the observed frames'; the predicted keep the model's
    p.options = options.dump();
  }

  // The camera height a fusion scales by: the one given, else the prediction's (a calib.txt), else the
  // assumed one.
  static fusion::FuseOptions with_camera_height(fusion::FuseOptions o, const Prediction& p) {
    if (o.camera_height > 0) {
      if (o.camera_height_from.empty()) o.camera_height_from = "given";
      return o;
    }
    const nlohmann::json recorded = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
    if (recorded.is_object() && recorded.contains("camera_height") && recorded["camera_height"].is_number() &&
        recorded["camera_height"].get<double>() > 0) {
      o.camera_height = recorded["camera_height"].get<double>();
      o.camera_height_from = "the clip's KITTI calib.txt";
    } else {
      o.camera_height = kAssumedCameraHeight;
      o.camera_height_from = "assumed (a dash camera; --camera-height gives the real one)";
    }
    return o;
  }

  // Streams the windows finished so far (see Callbacks::on_partial), paced by PartialPace.
  void stream_partial(const Prediction& so_far) {
    if (!pace_.due()) return;
    const auto start = Clock::now();
    try {
      auto partial = std::make_shared<PartialScene>();
      partial->scene = fusion::fuse_prediction(so_far, with_camera_height(o_.fuse, so_far));
      partial->splats = splat::init_from_scene(partial->scene, o_.splats);
      cb_.on_partial(std::move(partial));
    } catch (const Error& e) {  // windows that do not chain yet: the next call may
      spdlog::debug("{}: no partial scene yet: {}", in_.source, e.what());
    }
    pace_.took(seconds_since(start));
  }

  void refine() {
    if (!result_.has_prediction) return;
    result_.refinement = pose::refine_poses_once(result_.prediction, o_.refine);
    if (o_.travel == Travel::Road) road_travel();
    if (!o_.prediction_file.empty()) save_prediction(result_.prediction, o_.prediction_file, o_.half);
  }

  // Once per prediction, like the refinement it corrects: a prediction that records its travel keeps it.
  void road_travel() {
    Prediction& p = result_.prediction;
    const nlohmann::json recorded = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
    if (p.kind == Prediction::Kind::GroundTruth || (recorded.is_object() && recorded.contains("travel"))) return;
    const fusion::RoadTravelReport r = fusion::apply_road_travel(p);
    if (r.measured == 0) spdlog::warn("{}: --travel road: no window shows enough road; the travel stays the poses'", in_.source);
    spdlog::info("road travel: {} of {} windows measured on the road, {} rescaled ({} flows, {:.1f} s)", r.measured, r.windows,
                 r.changed, r.flows, r.seconds);
  }

  void fuse() {
    if (!result_.has_prediction) throw Error(in_.source + ": nothing to fuse (no prediction)");
    const fusion::FuseOptions options = with_camera_height(o_.fuse, result_.prediction);
    const auto start = Clock::now();
    result_.scene = fusion::fuse_prediction(result_.prediction, options, &result_.fuse_report);
    if (cb_.on_fused) cb_.on_fused(result_.scene);
    const double fusion_seconds = seconds_since(start);
    for (const auto& w : result_.fuse_report.warnings) spdlog::warn("{}", w);
    result_.prediction_error = fusion::instance_prediction_errors(result_.scene);
    if (o_.scene_dir.empty()) return;
    fusion::save_scene(result_.scene, o_.scene_dir);
    write_file_atomic(o_.scene_dir / "fusion_report.json",
                      fusion_report_json(result_, fusion_seconds).dump(1) + "\n");
  }

  const Scene4D& scene() const { return in_.kind == Input::Kind::Scene ? *in_.scene : result_.scene; }
  const splat::GaussianScene& splats() const { return in_.splats ? *in_.splats : result_.splats; }

  void make_splats() { result_.splats = splat::init_from_scene(scene(), o_.splats); }

  void write_exports() {
    if (o_.scene_dir.empty()) return;
    if (o_.exports.sequence_with_static)  // said first: each frame holds the whole static world
      spdlog::info("writing a full-frame splat sequence (static + moving splats in every frame): {}",
                   byte_text(splat::sequence_bytes(scene(), splats(), o_.exports)));
    result_.exports = splat::export_all(scene(), splats(), o_.scene_dir, o_.exports);
  }

  Input in_;
  const Options& o_;
  const LoadModel& load_model_;
  const LoadSegmenter& load_segmenter_;
  const Callbacks& cb_;
  std::future<WindowPredictor*> model_;
  PartialPace pace_{kPartialSeconds};
  Result result_;
};

}  // namespace

Result run(Input input, const Options& options, const Models& models, const Callbacks& callbacks) {
  return Run(std::move(input), options, models, callbacks).execute();
}

}  // namespace lfg::pipeline
