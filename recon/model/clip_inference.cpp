// Predictor::predict: a clip in overlapping windows, with a resumable per-window cache. No LibTorch
// here; each window goes through Predictor::predict_window.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/model/predictor.h"
#include "recon/prediction_io.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

fs::path window_cache_file(const fs::path& dir, int window) {
  char name[32];
  std::snprintf(name, sizeof name, "window_%05d.npz", window);
  return dir / name;
}

// Frames of a cached window, or nothing when the file is absent, unreadable, or was made with
// other weights, options or frames (its model/options strings differ from ours).
std::vector<PredictedFrame> load_cached_window(const fs::path& file, const std::string& model, const std::string& key,
                                               size_t frames, bool& stale) {
  if (!fs::exists(file)) return {};
  try {
    Prediction p = load_prediction(file);
    if (p.model == model && p.options == key && p.frames.size() == frames) return std::move(p.frames);
  } catch (const Error& e) {
    spdlog::debug("{}", e.what());
  }
  stale = true;
  return {};
}

}  // namespace

Prediction Predictor::predict(const Clip& clip, const PredictOptions& options, const PredictProgress& progress,
                              std::atomic<bool>* cancel, PredictStats* stats, const PredictedSoFar& on_window) {
  if (clip.frames.empty()) throw file_error(clip.source, "clip holds no frames");
  if (options.observed < 1) throw Error("observed frames per window must be at least 1");
  if (clip.frame_index.size() != clip.size() || clip.tick.size() != clip.size() || clip.time.size() != clip.size())
    throw file_error(clip.source, "clip frames, frame indices, ticks and times differ in number");
  const NetworkView view = network_view(clip.width(), clip.height(), options);
  const int future = future_frames(options);
  const auto windows = plan_windows(static_cast<int>(clip.size()), options.observed, options.stride);

  Prediction result;
  result.width = view.width;
  result.height = view.height;
  result.observed = windows.front().count;
  result.future = future;
  result.model = info().fingerprint;
  nlohmann::json run_options{{"model_path", info().path}, {"model_kind", info().config.kind()},
                             {"width", view.width},       {"height", view.height},
                             {"observed", result.observed}, {"future", future},
                             {"stride", windows.size() > 1 ? windows[1].first - windows[0].first : 0},
                             {"bf16", options.bf16_trunk()}, {"source", clip.source},
                             {"fps", clip.fps},            {"hz", clip.hz},
                             {"aspect", aspect_mode_name(options.aspect)}, {"network_view", view.to_json()}};
  // Only a GPU run records its device: CPU runs keep the keys (and so the caches) they always had.
  if (options.device != Device::Cpu) run_options["device"] = device_name(options.device);
  if (clip.intrinsics.valid()) {
    const Intrinsics k = view.to_network(clip.intrinsics);
    run_options["clip_intrinsics"] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
  }
  if (clip.camera_height > 0) run_options["camera_height"] = clip.camera_height;  // metres: fusion's scale
  result.options = run_options.dump();

  if (!options.cache_dir.empty()) ensure_writable_dir(options.cache_dir);

  PredictStats local;
  PredictStats& st = stats ? *stats : local;
  st = PredictStats{};
  st.windows = static_cast<int>(windows.size());
  bool stale_seen = false;
  for (size_t w = 0; w < windows.size(); ++w) {
    if (cancel && cancel->load()) {
      st.cancelled = true;
      break;
    }
    const Window& win = windows[w];
    nlohmann::json key = run_options;
    key["window"] = w;
    key["frames"] = std::vector<int>(clip.frame_index.begin() + win.first, clip.frame_index.begin() + win.first + win.count);
    const std::string key_text = key.dump();
    const fs::path cache_file = options.cache_dir.empty() ? fs::path() : window_cache_file(options.cache_dir, static_cast<int>(w));

    std::vector<PredictedFrame> frames;
    if (!cache_file.empty()) {
      bool stale = false;
      frames = load_cached_window(cache_file, result.model, key_text, static_cast<size_t>(win.count + future), stale);
      if (stale && !stale_seen) {
        spdlog::info("{}: cached windows were made with other weights or options; recomputing them",
                     options.cache_dir.string());
        stale_seen = true;
      }
    }
    if (!frames.empty()) {
      ++st.reused;
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<cv::Mat> observed(clip.frames.begin() + win.first, clip.frames.begin() + win.first + win.count);
      frames = predict_window(observed, options);
      const int last = win.first + win.count - 1;
      for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
        PredictedFrame& f = frames[i];
        f.window = static_cast<int>(w);
        if (i < win.count) {
          f.frame_index = clip.frame_index[win.first + i];
          f.time = clip.time[win.first + i];
          f.predicted_from = -1;
        } else {
          f.frame_index = clip.frame_of_tick(clip.tick[last] + i - win.count + 1);
          f.time = clip.time_of_frame(f.frame_index);
          f.predicted_from = clip.frame_index[last];
        }
      }
      st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++st.computed;
      if (!cache_file.empty()) {
        // The window alone under the run's header: the frames so far step aside while the header is
        // copied. Copying `result` whole copied every frame so far, once a window: 29 s of the street
        // student's 60 s highway run.
        std::vector<PredictedFrame> so_far;
        so_far.swap(result.frames);
        Prediction one = result;
        result.frames.swap(so_far);
        one.options = key_text;
        one.frames = frames;
        save_prediction(one, cache_file);
      }
    }
    for (auto& f : frames) result.frames.push_back(std::move(f));
    if (progress) progress(static_cast<int>(w + 1), st.windows);
    if (on_window) on_window(result);
  }
  return result;
}

}  // namespace lfg
