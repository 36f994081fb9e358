// In-viewer background inference with the bundled small LFG on a tiny synthetic clip (a folder of
// frames), the viewer driven headless: the progress bar runs from 0 to 1 while frames keep being drawn,
// the Cancel button stops the job and leaves only whole cache files, and reopening the clip takes every
// window from the cache (no second inference).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/ui_gl/recording_model.h"
#include "pipeline/cache_location.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"
#include "tests/ui_gl/headless_viewer.h"
#include "tests/ui_gl/synthetic_frames.h"

namespace lfg::ui {
namespace {
namespace fs = std::filesystem;

struct InferenceFixture {
  fs::path dir, clip, cache_root;
  std::shared_ptr<test::RecordingModel> log =
      std::make_shared<test::RecordingModel>(fs::path(LFG_SOURCE_DIR) / "assets" / "lfg-small.safetensors");
  ViewerOptions options;

  InferenceFixture(const std::string& name, int frames) : dir(test::scratch_dir(name)), cache_root(dir / "cache") {
    clip = test::synthetic_frames(dir, frames);
    options.load.pipeline.decode.hz = 10;
    options.load.pipeline.decode.fps = 10;  // the folder's frame rate (not assumed)
    options.load.pipeline.predict.threads = 1;  // the tests share the machine
    options.load.cache_root = cache_root;
    options.load.models = log->loader();
  }
  fs::path model() const { return fs::path(LFG_SOURCE_DIR) / "assets" / "lfg-small.safetensors"; }
  fs::path cache() const { return pipeline::predict_cache_dir(clip, cache_root); }
  // Window files in the cache; every one must load whole, and no temporary file may be left.
  std::map<fs::path, fs::file_time_type> cache_files() const {
    std::map<fs::path, fs::file_time_type> out;
    if (!fs::exists(cache())) return out;
    for (const auto& entry : fs::directory_iterator(cache())) {
      EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << "half-written: " << entry.path();
      if (entry.path().extension() != ".npz") continue;
      EXPECT_NO_THROW(load_prediction(entry.path())) << entry.path();
      out[entry.path()] = entry.last_write_time();
    }
    return out;
  }
};

TEST(UiGlInference, ProgressRunsToOneAndReopeningUsesTheCache) {
  InferenceFixture f("ui_gl_inference", 7);  // windows start at frames 0, 2, 4: 3 windows
  LFG_REQUIRE_FILE(f.model());
  auto h = test::make_headless_viewer(f.options);
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  h->idle();
  v.open(f.clip);
  ASSERT_TRUE(v.loading());
  std::vector<double> fractions;
  int frames_while_loading = 0;
  bool eta_seen = false, cancel_shown = false;
  ASSERT_TRUE(h->step_until(
      [&] {
        if (!v.loading()) return true;
        ++frames_while_loading;
        fractions.push_back(v.load_progress()->fraction());
        eta_seen |= v.load_progress()->eta_seconds() >= 0;
        cancel_shown |= v.item_rect("Cancel") != nullptr;
        return false;
      },
      300));
  h->idle();  // takes the finished job
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_EQ(v.last_error(), "");
  // The UI kept drawing: frames went by while the model ran, the progress window with them.
  EXPECT_GE(frames_while_loading, 3);
  EXPECT_TRUE(cancel_shown);
  EXPECT_TRUE(eta_seen);
  ASSERT_FALSE(fractions.empty());
  EXPECT_LT(fractions.front(), 0.1);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(v.load_progress()->fraction(), 1.0);
  EXPECT_EQ(v.load_progress()->stage(), "done");

  ASSERT_EQ(f.log->count(), 1u);
  const PredictStats first = f.log->last();
  EXPECT_EQ(first.windows, 3);
  EXPECT_EQ(first.computed, 3);
  EXPECT_EQ(first.reused, 0);
  const auto files = f.cache_files();
  EXPECT_EQ(files.size(), 3u);
  // Observed frames 0..6, and each window's future frames.
  const size_t cameras = v.state().timeline.timeline().ticks().size();
  EXPECT_GT(cameras, 7u);

  // Reopening: every window from the cache, none recomputed or rewritten, the same scene.
  v.open(f.clip);
  ASSERT_TRUE(h->wait_for_load(120));
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  ASSERT_EQ(f.log->count(), 2u);
  EXPECT_EQ(f.log->last().computed, 0);
  EXPECT_EQ(f.log->last().reused, 3);
  EXPECT_EQ(f.cache_files(), files);
  EXPECT_EQ(v.state().timeline.timeline().ticks().size(), cameras);
}

TEST(UiGlInference, CancelStopsTheJobAndLeavesOnlyWholeCacheFiles) {
  InferenceFixture f("ui_gl_inference_cancel", 11);  // windows start at frames 0, 2, 4, 6, 8: 5 windows
  LFG_REQUIRE_FILE(f.model());
  auto h = test::make_headless_viewer(f.options);
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  h->idle();
  v.open(f.clip);
  h->idle();  // draws the progress window with its Cancel button
  const ItemRect* cancel = v.item_rect("Cancel");
  ASSERT_NE(cancel, nullptr);
  const float x = cancel->cx(), y = cancel->cy();
  // Hold the button down until the first window is done, then let go: the button fires on release.
  h->step(x, y, false);
  const double first_window = 0.05 + 0.7 / 5;
  ASSERT_TRUE(h->step_until_pressed(x, y, [&] { return !v.loading() || v.load_progress()->fraction() >= first_window; }, 120));
  ASSERT_TRUE(v.loading()) << "finished before the test could cancel";
  h->step(x, y, false);
  ASSERT_TRUE(h->wait_for_load(120));
  // What was streamed before the cancel stays on screen: the windows finished so far.
  ASSERT_TRUE(v.has_scene());
  EXPECT_NE(v.status().find("streaming"), std::string::npos) << v.status();
  EXPECT_EQ(v.last_error(), "") << "a cancel is not an error";
  ASSERT_EQ(f.log->count(), 1u);
  const PredictStats cancelled = f.log->last();
  EXPECT_TRUE(cancelled.cancelled);
  EXPECT_GE(cancelled.computed, 1);
  EXPECT_LT(cancelled.computed, 5);
  EXPECT_EQ(f.cache_files().size(), static_cast<size_t>(cancelled.computed));

  // Reopening finishes the job, reusing the windows done before the cancel.
  v.open(f.clip);
  ASSERT_TRUE(h->wait_for_load(300));
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_EQ(f.log->last().reused, cancelled.computed);
  EXPECT_EQ(f.log->last().computed, 5 - cancelled.computed);
  EXPECT_EQ(f.cache_files().size(), 5u);
}

// Streaming (issue 14, item 3): the windows finished so far are fused and shown while the rest are
// still predicted, so the 3D view is not black for the whole run; the finished scene then replaces it
// with every frame, keeping the cursor.
TEST(UiGlInference, AClipIsShownWhileItIsStillPredicted) {
  InferenceFixture f("ui_gl_streaming", 13);  // windows start at frames 0, 2, ..., 10: 6 windows
  LFG_REQUIRE_FILE(f.model());
  auto h = test::make_headless_viewer(f.options);
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  h->idle();
  v.open(f.clip);
  ASSERT_TRUE(h->step_until([&] { return v.has_scene() || !v.loading(); }, 300));
  ASSERT_TRUE(v.loading()) << "the scene appeared only when the whole clip was done: " << v.last_error();
  const size_t partial_cameras = v.scene()->scene.cameras.size();
  EXPECT_GT(partial_cameras, 0u);
  EXPECT_NE(v.status().find("streaming"), std::string::npos) << v.status();
  EXPECT_GT(v.scene_view().points_drawn() + 0, 0u) << "the partial scene is drawn";
  ASSERT_TRUE(h->wait_for_load(300)) << v.last_error();
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_GT(v.scene()->scene.cameras.size(), partial_cameras) << "the finished scene holds every window";
  EXPECT_TRUE(v.scene()->prediction.has_value()) << "the frame panel's maps come with the finished scene";
}

// Opened by the test: the decoded hand-off below waits on it, so the viewer can be looked at with the
// decoded frames alone for as long as the test likes (or until the load is cancelled).
struct Gate {
  std::mutex mutex;
  std::condition_variable changed;
  bool open = false;
  void release() {
    std::lock_guard<std::mutex> lock(mutex);
    open = true;
    changed.notify_all();
  }
};

// Mean absolute difference (0..255 per channel) between the frame panel's picture in the last frame
// and RGB scaled to it; the picture's one-pixel rim is left out.
double frame_panel_difference(test::HeadlessViewer& h, const cv::Mat& rgb) {
  const ItemRect* r = h.viewer().item_rect("frame image");
  if (!r) return 255;
  const cv::Rect item(cvRound(r->x0), cvRound(r->y0), cvRound(r->x1 - r->x0), cvRound(r->y1 - r->y0));
  cv::Mat expected;
  cv::resize(rgb, expected, item.size(), 0, 0, cv::INTER_AREA);
  const cv::Rect inner(1, 1, item.width - 2, item.height - 2);
  cv::Mat shown;
  cv::cvtColor(h.picture()(inner + item.tl()), shown, cv::COLOR_RGBA2RGB);
  return cv::norm(shown, expected(inner), cv::NORM_L1) / (3.0 * inner.area());
}

// Streaming (issue 14, item 3), before the first window: the decoded frames are on the timeline (the
// whole clip) and in the frame panel at once, scrubbing works, and the first streamed window keeps
// the cursor. The real predictor runs; its decoded hand-off is held until the test lets it go.
TEST(UiGlInference, DecodedFramesAreOnScreenBeforeTheFirstWindow) {
  InferenceFixture f("ui_gl_decoded", 13);  // 13 frames at 10 Hz; windows start at frames 0, 2, ..., 10
  LFG_REQUIRE_FILE(f.model());
  auto gate = std::make_shared<Gate>();
  auto handed = std::make_shared<Clip>();  // the decoded frames at the network's size, as the viewer gets them
  // The pipeline hands the viewer the decoded frames just before the model runs; the model then waits.
  f.log->hold_with([gate, handed, model = f.log.get()](const Clip& clip, const PredictOptions& options,
                                                       std::atomic<bool>* cancel) {
    const NetworkView view = model->network_view(clip.width(), clip.height(), options);
    std::unique_lock<std::mutex> lock(gate->mutex);
    *handed = clip;
    for (auto& frame : handed->frames) frame = view.apply(frame);
    while (!gate->open && !(cancel && *cancel)) gate->changed.wait_for(lock, std::chrono::milliseconds(10));
  });
  auto h = test::make_headless_viewer(f.options);
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  h->idle();
  v.open(f.clip);
  ASSERT_TRUE(h->step_until([&] { return !v.state().timeline.timeline().empty() || !v.loading(); }, 120));
  ASSERT_TRUE(v.loading()) << v.last_error();
  h->idle();
  Clip frames;
  {
    std::lock_guard<std::mutex> lock(gate->mutex);
    frames = *handed;
  }
  ASSERT_EQ(frames.size(), 13u);

  // The whole clip on the timeline, every frame waiting for the model; no scene yet.
  EXPECT_FALSE(v.has_scene());
  const Timeline& waiting = v.state().timeline.timeline();
  ASSERT_EQ(waiting.ticks().size(), 13u);
  EXPECT_TRUE(std::all_of(waiting.ticks().begin(), waiting.ticks().end(), [](const TimelineTick& k) { return k.waiting; }));
  EXPECT_NEAR(waiting.end(), 1.3, 1e-6);
  EXPECT_NE(v.status().find("decoded 13 frames"), std::string::npos) << v.status();
  // The frame panel shows the decoded frame at the cursor (frame 0).
  const double on_0 = frame_panel_difference(*h, frames.frames[0]);
  EXPECT_LT(on_0, 6.0);

  // Scrubbing: a drag on the bar to frame 9 shows frame 9.
  const float x = v.timeline_x0() + (v.timeline_x1() - v.timeline_x0()) * static_cast<float>(0.9 / 1.3);
  h->step(x, v.timeline_y(), false);
  h->step(x, v.timeline_y(), true);
  h->step(x, v.timeline_y(), false);
  h->idle();
  const double cursor = v.state().timeline.time();
  EXPECT_NEAR(cursor, 0.9, 1e-6);
  const double on_9 = frame_panel_difference(*h, frames.frames[9]), against_0 = frame_panel_difference(*h, frames.frames[0]);
  std::printf("frame panel against the decoded frame (mean abs, 0-255): %.2f at frame 0, %.2f at frame 9 (%.2f against frame 0)\n",
              on_0, on_9, against_0);
  EXPECT_LT(on_9, 6.0);
  EXPECT_LT(on_9, against_0) << "the comparison tells frames apart";

  // The first window arrives: a scene, the cursor where it was, the clip's length kept by the frames
  // no window holds yet; then the finished scene, with the same cursor and no frame waiting.
  gate->release();
  ASSERT_TRUE(h->step_until([&] { return v.has_scene() || !v.loading(); }, 300));
  EXPECT_TRUE(v.loading()) << "the scene appeared only when the whole clip was done: " << v.last_error();
  EXPECT_NEAR(v.state().timeline.time(), cursor, 1e-9) << "the first window keeps the cursor";
  EXPECT_NEAR(v.state().timeline.timeline().end(), 1.3, 1e-6);
  ASSERT_TRUE(h->wait_for_load(300)) << v.last_error();
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_NEAR(v.state().timeline.time(), cursor, 1e-9) << "the finished scene keeps the cursor";
  const auto& ticks = v.state().timeline.timeline().ticks();
  EXPECT_TRUE(std::none_of(ticks.begin(), ticks.end(), [](const TimelineTick& k) { return k.waiting; }));
  // The decoded frames were the model's input: the prediction's images are those pixels.
  ASSERT_TRUE(v.scene()->prediction.has_value());
  const Prediction& p = *v.scene()->prediction;
  EXPECT_EQ(frames.width(), p.width);
  EXPECT_EQ(frames.height(), p.height);
  for (const auto& frame : p.frames)
    if (frame.frame_index == 9 && !frame.is_future) {
      const cv::Mat image(p.height, p.width, CV_8UC3, const_cast<uint8_t*>(frame.image.data()));
      EXPECT_EQ(cv::norm(image, frames.frames[9], cv::NORM_INF), 0.0);
    }
}

// Issue 14's goal on the real 221-frame highway clip (89 frames at 10 Hz): its decoded frames on
// screen, and the first picture (the first window, streamed), within 2 s of opening it. First picture,
// measured on the idle 2-core machine: 2.05 s, then 1.77-1.79 s once the weights load while the clip
// decodes (the whole clip takes 26-29 s). Decoded frames on screen: 1.35-2.09 s with other jobs keeping
// the 2 cores at a load of 2-4.7 (the first picture 1.9-6.5 s then). Asserted at 10 s, as CI shares its
// cores; the rest of the load is cancelled.
TEST(UiGlInference, ARealClipShowsItsFirstPictureWithinSeconds) {
  const fs::path clip = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(clip);
  const fs::path weights = fs::path(LFG_SOURCE_DIR) / "assets" / "lfg-small.safetensors";
  LFG_REQUIRE_FILE(weights);
  test::RecordingModel model(weights);
  ViewerOptions options;
  options.load.pipeline.decode.hz = 10;  // lfg4d view's default
  options.load.cache_root = test::scratch_dir("ui_gl_first_picture_real") / "cache";
  options.load.models = model.loader();
  auto h = test::make_headless_viewer(options);
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  h->idle();
  const auto start = std::chrono::steady_clock::now();
  const auto since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  v.open(clip);
  // The decoded frames first: the whole clip on the timeline and the frame at the cursor in the panel.
  ASSERT_TRUE(h->step_until([&] { return v.item_rect("frame image") || !v.loading(); }, 300)) << v.last_error();
  const double frames_seconds = since_start();
  const size_t ticks = v.state().timeline.timeline().ticks().size();
  ASSERT_TRUE(h->step_until([&] { return v.has_scene() || !v.loading(); }, 300)) << v.last_error();
  const double seconds = since_start();
  std::printf("%s: %zu decoded frames on screen after %.2f s, first picture after %.2f s\n", clip.filename().c_str(),
              ticks, frames_seconds, seconds);
  EXPECT_GT(v.state().timeline.timeline().end(), 8.5) << "the whole 8.8 s clip is on the timeline before the first window";
  EXPECT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_TRUE(v.loading()) << "the first picture came only with the whole clip";
  EXPECT_LT(frames_seconds, 10.0);
  EXPECT_LT(seconds, 10.0);
}  // the viewer's destructor cancels the load between windows

}  // namespace
}  // namespace lfg::ui
