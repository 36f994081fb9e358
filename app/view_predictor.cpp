#include "app/view_predictor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <future>
#include <opencv2/core/utility.hpp>

#include "recon/clip.h"
#include "recon/model/cache_location.h"
#include "recon/pose/pose_refine.h"

namespace lfg::app {
namespace fs = std::filesystem;

namespace {

// CLIP's frames as the network sees them (VIEW's crop or pad, resized), the images its prediction will carry.
Clip network_frames(const Clip& clip, const NetworkView& view) {
  Clip out = clip;
  cv::parallel_for_(cv::Range(0, static_cast<int>(out.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) out.frames[i] = view.apply(clip.frames[i]);
  });
  if (clip.intrinsics.valid()) out.intrinsics = view.to_network(clip.intrinsics);
  return out;
}

}  // namespace

ui::PredictClip make_view_predictor(ViewPredictorOptions o) {
  return [o](const fs::path& path, ui::Progress& progress, const ui::PartialPrediction& so_far,
             const ui::DecodedClip& decoded) {
    // The weights load while the clip decodes: on a long clip both take a while, and the first
    // window (the first picture, streamed) waits for both.
    progress.set(0.01, "loading the model and reading the clip");
    std::future<Predictor> loading = std::async(std::launch::async, [&o] { return Predictor::load(o.model); });
    const Clip clip = load_clip(path, o.clip);
    Predictor predictor = loading.get();
    if (progress.cancelled()) throw ui::Cancelled();
    PredictOptions options = o.predict;
    options.cache_dir = predict_cache_dir(path, o.cache_root);
    options.aspect = o.clip_aspect;
    if (decoded) decoded(network_frames(clip, predictor.network_view(clip.width(), clip.height(), options)));
    progress.set(0.05, "running the model");
    progress.measure_from();  // the ETA comes from the windows the model finishes
    PredictStats stats;
    std::atomic<bool> cancel{false};
    Prediction prediction = predictor.predict(
        clip, options,
        [&](int done, int total) {
          progress.set(0.05 + 0.7 * done / std::max(1, total),
                       "window " + std::to_string(done) + " of " + std::to_string(total));
          if (progress.cancelled()) cancel = true;
        },
        &cancel, &stats, so_far);
    if (o.on_finished) o.on_finished(stats);
    if (stats.cancelled || progress.cancelled()) throw ui::Cancelled();
    spdlog::info("view: {} windows ({} from the cache at {})", stats.windows, stats.reused, options.cache_dir.string());
    pose::refine_poses_once(prediction, o.refine);
    return prediction;
  };
}

}  // namespace lfg::app
