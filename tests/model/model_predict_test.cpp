// Windowed inference over clips: window planning, input sizes, frame bookkeeping of observed and
// future frames, the per-window cache, and the `lfg4d predict` command on a synthetic and a real clip.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "recon/model/predictor.h"
#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

TEST(ModelWindows, CoverEveryFrameWithOverlap) {
  for (int frames : {1, 2, 3, 4, 5, 7, 10, 11})
    for (int n : {1, 2, 3, 6})
      for (int stride : {0, 1, 2, 9}) {
        SCOPED_TRACE(std::to_string(frames) + " frames, N=" + std::to_string(n) + ", stride " + std::to_string(stride));
        const auto w = plan_windows(frames, n, stride);
        ASSERT_FALSE(w.empty());
        std::set<int> covered;
        for (size_t i = 0; i < w.size(); ++i) {
          EXPECT_EQ(w[i].count, std::min(n, frames));
          EXPECT_GE(w[i].first, 0);
          EXPECT_LE(w[i].first + w[i].count, frames);
          for (int f = w[i].first; f < w[i].first + w[i].count; ++f) covered.insert(f);
          if (i > 0 && n > 1) {
            EXPECT_GT(w[i].first, w[i - 1].first);
            EXPECT_GE(w[i - 1].first + w[i - 1].count - w[i].first, 1) << "windows " << i - 1 << " and " << i << " do not overlap";
          }
        }
        EXPECT_EQ(static_cast<int>(covered.size()), frames);
      }
  const auto w = plan_windows(7, 3);  // stride 2: [0,3) [2,5) [4,7)
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[1].first, 2);
  EXPECT_EQ(w[2].first, 4);
  EXPECT_EQ(plan_windows(8, 3).back().first, 5);  // the last window ends on the last frame
}

TEST(ModelPreprocess, Pi3SizeRuleMatchesTheReference) {
  // Values the reference rule gives (pi3/utils/basic.py; the model notes list 1920x1080 and 1600x900).
  EXPECT_EQ(pi3_input_size(1920, 1080), (InputSize{672, 378}));
  EXPECT_EQ(pi3_input_size(1600, 900), (InputSize{672, 378}));
  const InputSize s = pi3_input_size(960, 540);
  EXPECT_LE(s.width * s.height, 255000);
  EXPECT_EQ(s.width % 14, 0);
  EXPECT_EQ(s.height % 14, 0);
  EXPECT_EQ(pi3_input_size(98, 56), (InputSize{672, 378}));  // small frames scale up
}

TEST(ModelPreprocess, FramesAtTheSizeAreNotResampled) {
  cv::Mat frame(56, 98, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat same = resize_for_network(frame, {98, 56});
  EXPECT_EQ(same.data, frame.data);
  const cv::Mat smaller = resize_for_network(frame, {42, 28});
  EXPECT_EQ(smaller.cols, 42);
  EXPECT_EQ(smaller.at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
}

Clip synthetic_clip(int frames) {
  SynthOptions o;
  o.frames = frames;
  o.width = 98;
  o.height = 56;
  o.hz = 10;
  const SynthClip synth = render_synthetic_clip(o);
  Clip clip;
  clip.source = "synthetic";
  clip.fps = 10;
  clip.hz = 5;  // every second frame of a 10 fps video: frame_index 2i, time 0.2 i
  clip.source_frames = 2 * frames;
  for (int i = 0; i < frames; ++i) clip.add(synth.frames[i], i);
  return clip;
}

PredictOptions small_options(const fs::path& cache) {
  PredictOptions o;
  o.observed = 3;
  o.future = 2;
  o.size = {98, 56};
  o.threads = 1;  // tiny models gain nothing from more
  o.cache_dir = cache;
  return o;
}

TEST(ModelPredict, SyntheticClipWindowsFramesAndCache) {
  const fs::path dir = test::scratch_dir("predict_synth");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  const Clip clip = synthetic_clip(7);
  const PredictOptions options = small_options(dir / "cache");
  PredictStats stats;
  std::vector<std::pair<int, int>> progress;
  const Prediction p = predictor.predict(clip, options, [&](int d, int t) { progress.push_back({d, t}); }, nullptr, &stats);

  EXPECT_EQ(stats.windows, 3);
  EXPECT_EQ(stats.computed, 3);
  EXPECT_EQ(progress.back(), std::make_pair(3, 3));
  EXPECT_EQ(p.width, 98);
  EXPECT_EQ(p.height, 56);
  EXPECT_EQ(p.observed, 3);
  EXPECT_EQ(p.future, 2);
  ASSERT_EQ(p.frames.size(), 15u);
  std::set<int> covered;
  for (int w = 0; w < 3; ++w) {
    const auto frames = p.window_frames(w);
    ASSERT_EQ(frames.size(), 5u);
    const int first = 2 * w;  // windows start at sampled frames 0, 2, 4
    for (int i = 0; i < 3; ++i) {
      EXPECT_FALSE(frames[i]->is_future);
      EXPECT_EQ(frames[i]->frame_index, clip.frame_index[first + i]);
      EXPECT_DOUBLE_EQ(frames[i]->time, clip.time[first + i]);
      EXPECT_EQ(frames[i]->predicted_from, -1);
      EXPECT_EQ(frames[i]->image.size(), 98u * 56 * 3);
      covered.insert(frames[i]->frame_index);
    }
    const int last = clip.frame_index[first + 2];
    for (int k = 1; k <= 2; ++k) {
      const PredictedFrame& f = *frames[2 + k];
      EXPECT_TRUE(f.is_future);
      EXPECT_EQ(f.frame_index, last + 2 * k);  // the source frame of tick (last + k): 2 source frames a tick
      EXPECT_NEAR(f.time, clip.time[first + 2] + 0.2 * k, 1e-9);
      EXPECT_EQ(f.predicted_from, last);
      EXPECT_EQ(f.image, frames[2]->image);  // the last observed image, as the colour source
    }
    if (w > 0) {
      EXPECT_EQ(frames[0]->frame_index, p.window_frames(w - 1)[2]->frame_index);  // one shared frame
    }
  }
  EXPECT_EQ(covered.size(), clip.size());
  for (const auto& f : p.frames) {
    ASSERT_EQ(f.local_points.size(), 98u * 56 * 3);
    ASSERT_EQ(f.world_points.size(), f.local_points.size());
    ASSERT_EQ(f.confidence.size(), 98u * 56);
    ASSERT_EQ(f.semantics.size(), 98u * 56 * 7);
    ASSERT_EQ(f.motion.size(), 98u * 56);
    float sum = 0;
    for (int c = 0; c < 7; ++c) sum += f.semantics[1000 * 7 + c];
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    for (float c : f.confidence) ASSERT_TRUE(c >= 0 && c <= 1);
    for (size_t i = 2; i < f.local_points.size(); i += 3) ASSERT_GT(f.local_points[i], 0.0f);  // exp depth
    const Eigen::Matrix3f r = f.cam_to_world.topLeftCorner<3, 3>();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3f::Identity()).norm(), 0, 1e-4);
    EXPECT_NEAR(r.determinant(), 1, 1e-4);
    // world = R * local + t
    const Eigen::Vector3f local(f.local_points[300], f.local_points[301], f.local_points[302]);
    const Eigen::Vector3f world(f.world_points[300], f.world_points[301], f.world_points[302]);
    EXPECT_LT((r * local + f.cam_to_world.topRightCorner<3, 1>() - world).norm(), 1e-3f * (1 + world.norm()));
    // Intrinsics are the least-squares pinhole fit of the local points (random weights need not give a valid one).
    const Intrinsics k = fit_intrinsics(f.local_points, 98, 56);
    EXPECT_EQ(f.intrinsics.fx, k.fx);
    EXPECT_EQ(f.intrinsics.cy, k.cy);
  }

  // The npz holds the documented arrays with the documented shapes.
  save_prediction(p, dir / "p.npz");
  const NpzArchive npz = read_npz(dir / "p.npz");
  EXPECT_EQ(npz.at("local_points").shape, (std::vector<int64_t>{15, 56, 98, 3}));
  EXPECT_EQ(npz.at("points").shape, (std::vector<int64_t>{15, 56, 98, 3}));
  EXPECT_EQ(npz.at("conf").shape, (std::vector<int64_t>{15, 56, 98}));
  EXPECT_EQ(npz.at("semantics").shape, (std::vector<int64_t>{15, 56, 98, 7}));
  EXPECT_EQ(npz.at("motion").shape, (std::vector<int64_t>{15, 56, 98}));
  EXPECT_EQ(npz.at("camera_poses").shape, (std::vector<int64_t>{15, 4, 4}));
  EXPECT_EQ(npz.at("images").shape, (std::vector<int64_t>{15, 56, 98, 3}));
  EXPECT_EQ(npz.at("is_future").values<uint8_t>(), (std::vector<uint8_t>{0, 0, 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 1}));

  // A rerun reuses every window and gives the same numbers.
  PredictStats again;
  const Prediction q = predictor.predict(clip, options, {}, nullptr, &again);
  EXPECT_EQ(again.reused, 3);
  EXPECT_EQ(again.computed, 0);
  ASSERT_EQ(q.frames.size(), p.frames.size());
  EXPECT_EQ(q.frames[7].local_points, p.frames[7].local_points);
  EXPECT_EQ(q.frames[7].frame_index, p.frames[7].frame_index);
  EXPECT_EQ(q.frames[9].is_future, true);

  // Other options or other weights: the cache is detected as foreign and recomputed.
  PredictOptions shorter = options;
  shorter.future = 1;
  PredictStats other;
  predictor.predict(clip, shorter, {}, nullptr, &other);
  EXPECT_EQ(other.reused, 0);
  EXPECT_EQ(other.computed, 3);
  Predictor different = Predictor::load(test::write_tiny_model(dir / "other.safetensors", true, 99));
  different.predict(clip, options, {}, nullptr, &other);
  EXPECT_EQ(other.reused, 0);
}

TEST(ModelPredict, Pi3CheckpointRunsWithoutFutureFrames) {
  const fs::path dir = test::scratch_dir("predict_pi3");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "pi3.safetensors", false));
  EXPECT_EQ(predictor.info().config.kind(), "pi3");
  PredictOptions options = small_options({});
  EXPECT_EQ(predictor.future_frames(options), 0);
  const Prediction p = predictor.predict(synthetic_clip(4), options);
  EXPECT_EQ(p.future, 0);
  ASSERT_EQ(p.frames.size(), 6u);  // windows [0,3) and [1,4)
  for (const auto& f : p.frames) {
    EXPECT_FALSE(f.is_future);
    EXPECT_TRUE(f.semantics.empty());
    EXPECT_TRUE(f.motion.empty());
  }
}

TEST(ModelPredict, CancelStopsBetweenWindows) {
  const fs::path dir = test::scratch_dir("predict_cancel");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  std::atomic<bool> cancel{false};
  PredictStats stats;
  const Prediction p = predictor.predict(synthetic_clip(7), small_options({}), [&](int done, int) { cancel = done == 1; },
                                         &cancel, &stats);
  EXPECT_TRUE(stats.cancelled);
  EXPECT_EQ(stats.computed, 1);
  EXPECT_EQ(p.frames.size(), 5u);
}

TEST(ModelPredict, Bf16TrunkStaysCloseToFloat32) {
  const fs::path dir = test::scratch_dir("predict_bf16");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  const Clip clip = synthetic_clip(3);
  PredictOptions options = small_options({});
  const auto f32 = predictor.predict_window(clip.frames, options);
  options.bf16 = true;
  const auto bf16 = predictor.predict_window(clip.frames, options);
  ASSERT_EQ(bf16.size(), f32.size());
  double err = 0, ref = 0;
  for (size_t i = 0; i < f32[0].local_points.size(); ++i) {
    err = std::max(err, static_cast<double>(std::abs(bf16[0].local_points[i] - f32[0].local_points[i])));
    ref = std::max(ref, static_cast<double>(std::abs(f32[0].local_points[i])));
  }
  EXPECT_GT(err, 0);           // it really ran in another precision
  EXPECT_LT(err, 0.1 * ref);   // and stays in the same ballpark
}

// The command line, on a folder of synthetic PNG frames: output written, rerun reuses the cache.
TEST(ModelPredictCommand, SyntheticFramesFolderAndRerun) {
  const fs::path bin = test::lfg4d_binary();
  LFG_REQUIRE_FILE(bin);
  const fs::path dir = test::scratch_dir("predict_cmd");
  const Clip clip = synthetic_clip(5);
  fs::create_directories(dir / "frames");
  for (size_t i = 0; i < clip.size(); ++i) {
    cv::Mat bgr;
    cv::cvtColor(clip.frames[i], bgr, cv::COLOR_RGB2BGR);
    char name[32];
    std::snprintf(name, sizeof name, "%04zu.png", i);
    cv::imwrite((dir / "frames" / name).string(), bgr);
  }
  const fs::path model = test::write_tiny_model(dir / "lfg.safetensors", true);
  const std::string cmd = bin.string() + " predict --model " + model.string() + " --input " + (dir / "frames").string() +
                          " --out " + (dir / "p.npz").string() + " --size 98x56 --observed 3 --future 2 --threads 1";
  std::string out;
  ASSERT_EQ(test::run_command(cmd, &out), 0) << out;
  EXPECT_NE(out.find("2 windows computed"), std::string::npos) << out;
  const Prediction p = load_prediction(dir / "p.npz");
  EXPECT_EQ(p.frames.size(), 10u);
  EXPECT_EQ(p.frames[3].is_future, true);
  EXPECT_EQ(p.frames[5].frame_index, 2);
  ASSERT_EQ(test::run_command(cmd, &out), 0) << out;
  EXPECT_NE(out.find("0 windows computed, 2 reused from the cache"), std::string::npos) << out;
  EXPECT_NE(test::run_command(bin.string() + " predict --model " + model.string() + " --input " +
                                  (dir / "frames").string() + " --out " + (dir / "q.npz").string() + " --size 100x56",
                              &out),
            0);
  EXPECT_NE(out.find("not a positive multiple of the patch size"), std::string::npos) << out;
}

// End to end on the real 960x540 H.264 clip (with an audio track), a few frames, tiny model, LFG's
// default 518x294 resize.
TEST(ModelPredictCommand, RealHighwayClip) {
  const fs::path bin = test::lfg4d_binary();
  const fs::path video = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(bin);
  LFG_REQUIRE_FILE(video);
  const fs::path dir = test::scratch_dir("predict_real");
  const fs::path model = test::write_tiny_model(dir / "lfg.safetensors", true);
  std::string out;
  ASSERT_EQ(test::run_command(bin.string() + " predict --model " + model.string() + " --input " + video.string() +
                                  " --out " + (dir / "p.npz").string() + " --hz 2 --max-frames 4 --observed 3 --threads 2",
                              &out),
            0)
      << out;
  const Prediction p = load_prediction(dir / "p.npz");
  EXPECT_EQ(p.width, 518);
  EXPECT_EQ(p.height, 294);
  ASSERT_EQ(p.frames.size(), 10u);  // windows [0,3) and [1,4), 3 + 2 frames each
  EXPECT_EQ(p.frames[0].frame_index, 0);
  EXPECT_GT(p.frames[1].frame_index, 0);
  EXPECT_TRUE(p.frames[4].is_future);
  EXPECT_GT(p.frames[4].frame_index, p.frames[2].frame_index);
}

}  // namespace
}  // namespace lfg
