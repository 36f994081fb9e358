// Time and aspect in windowed inference: future frames predict source frames on the sampling grid
// (sharing frame_index and time with the observation of the same tick), folders of frames honour
// --fps, and fixed-size network inputs of another aspect are cropped or padded, recorded in the
// prediction and reproduced when fusion takes colours from the clip.
#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"
#include "recon/fusion/clip_colours.h"
#include "recon/model/predictor.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

PredictOptions tiny_options(InputSize size) {
  PredictOptions o;
  o.observed = 3;
  o.future = 2;
  o.size = size;
  o.threads = 1;
  return o;
}

// Every future frame predicts a frame on the grid: where that tick was also observed, frame_index
// and time are the observed frame's exactly; the time is always frame_index / fps.
void expect_future_frames_on_the_grid(const Prediction& p, double fps) {
  std::map<int, double> observed;  // frame_index -> time
  for (const auto& f : p.frames)
    if (!f.is_future) observed[f.frame_index] = f.time;
  int shared = 0;
  for (const auto& f : p.frames) {
    EXPECT_NEAR(f.time, f.frame_index / fps, 1e-12) << "frame " << f.frame_index;
    if (!f.is_future) continue;
    if (auto it = observed.find(f.frame_index); it != observed.end()) {
      EXPECT_EQ(f.time, it->second);
      ++shared;
    }
  }
  EXPECT_GT(shared, 0);
}

// 25 fps at 10 Hz: sampled frames 0, 3, 5, 8, 10, 13, 15 (ticks 0..6). Window 0 observes ticks 0-2
// and predicts ticks 3, 4 = frames 8 and 10, which window 1 observes; the old extrapolation with the
// first step (3 frames) predicted 8 and 11, between observed samples.
TEST(ModelClipTime, FutureFramesPredictTheSourceFramesOfLaterTicks) {
  const fs::path dir = test::scratch_dir("clip_time_ticks");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  SynthOptions so;
  so.frames = 7;
  so.width = 98;
  so.height = 56;
  const SynthClip synth = render_synthetic_clip(so);
  Clip clip;
  clip.source = "synthetic";
  clip.fps = 25;
  clip.hz = 10;
  for (int k = 0; k < 7; ++k) clip.add(synth.frames[k], k);
  ASSERT_EQ(clip.frame_index, (std::vector<int>{0, 3, 5, 8, 10, 13, 15}));

  const Prediction p = predictor.predict(clip, tiny_options({98, 56}));
  ASSERT_EQ(p.num_windows(), 3);  // [0,3) [2,5) [4,7)
  const std::vector<std::vector<int>> expected{{0, 3, 5, 8, 10}, {5, 8, 10, 13, 15}, {10, 13, 15, 18, 20}};
  for (int w = 0; w < 3; ++w) {
    const auto frames = p.window_frames(w);
    ASSERT_EQ(frames.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(frames[i]->frame_index, expected[w][i]) << "window " << w << " frame " << i;
      EXPECT_NEAR(frames[i]->time, expected[w][i] / 25.0, 1e-12);
    }
    EXPECT_EQ(frames[3]->predicted_from, expected[w][2]);
  }
  expect_future_frames_on_the_grid(p, 25);
  const auto options = nlohmann::json::parse(p.options);
  EXPECT_EQ(options["fps"], 25);
  EXPECT_EQ(options["hz"], 10);
}

// The same through the command line on a folder of PNG frames read at --fps 25.
TEST(ModelClipTime, FolderOfFramesAtItsFpsThroughPredict) {
  const fs::path bin = test::lfg4d_binary();
  LFG_REQUIRE_FILE(bin);
  const fs::path dir = test::scratch_dir("clip_time_cmd");
  SynthOptions so;
  so.frames = 16;
  so.width = 98;
  so.height = 56;
  const SynthClip synth = render_synthetic_clip(so);
  fs::create_directories(dir / "frames");
  for (int i = 0; i < 16; ++i) {
    cv::Mat bgr;
    cv::cvtColor(synth.frames[i], bgr, cv::COLOR_RGB2BGR);
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i);
    cv::imwrite((dir / "frames" / name).string(), bgr);
  }
  const fs::path model = test::write_tiny_model(dir / "lfg.safetensors", true);
  std::string out;
  ASSERT_EQ(test::run_command(bin.string() + " predict --model " + model.string() + " --input " + (dir / "frames").string() +
                                  " --fps 25 --hz 10 --out " + (dir / "p.npz").string() +
                                  " --size 98x56 --observed 3 --future 2 --threads 1 --no-cache",
                              &out),
            0)
      << out;
  EXPECT_EQ(out.find("assuming"), std::string::npos) << out;  // the rate was given, not assumed
  const Prediction p = load_prediction(dir / "p.npz");
  ASSERT_EQ(p.frames.size(), 15u);
  std::vector<int> indices;
  for (const auto& f : p.frames) indices.push_back(f.frame_index);
  EXPECT_EQ(indices, (std::vector<int>{0, 3, 5, 8, 10, 5, 8, 10, 13, 15, 10, 13, 15, 18, 20}));
  expect_future_frames_on_the_grid(p, 25);
  EXPECT_NEAR(p.frames[4].time, 0.4, 1e-12);

  // Without --fps the folder is read at 10 fps, and says so.
  ASSERT_EQ(test::run_command(bin.string() + " predict --model " + model.string() + " --input " + (dir / "frames").string() +
                                  " --max-frames 3 --out " + (dir / "q.npz").string() + " --size 98x56 --threads 1 --no-cache",
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("assuming 10 fps (set it with --fps)"), std::string::npos) << out;
  const Prediction q = load_prediction(dir / "q.npz");
  EXPECT_NEAR(q.frames[2].time, 0.2, 1e-12);
}

// Textured 1241x376 frames (the KITTI size): random noise, seeded.
Clip kitti_sized_clip(int frames) {
  Clip clip;
  clip.source = "kitti-sized";
  clip.fps = 10;
  cv::RNG rng(5);
  for (int k = 0; k < frames; ++k) {
    cv::Mat rgb(376, 1241, CV_8UC3);
    rng.fill(rgb, cv::RNG::UNIFORM, 0, 256);
    clip.add(rgb, k);
  }
  clip.intrinsics = {718.856f, 718.856f, 607.1928f, 185.2157f};
  return clip;
}

TEST(ModelClipTime, WideFramesAreCroppedForAFixedSizeAndTheCropIsRecorded) {
  const fs::path dir = test::scratch_dir("clip_time_crop");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  Clip clip = kitti_sized_clip(3);
  const PredictOptions options = tiny_options({98, 56});
  const NetworkView view = predictor.network_view(1241, 376, options);
  EXPECT_EQ(view.kind, NetworkView::Kind::Crop);
  EXPECT_EQ(view.region, cv::Rect(291, 0, 658, 376));  // round(376 * 98/56) = 658 wide, centred

  Prediction p = predictor.predict(clip, options);
  ASSERT_EQ(p.frames.size(), 5u);
  const auto recorded = nlohmann::json::parse(p.options);
  EXPECT_EQ(recorded["aspect"], "crop");
  EXPECT_EQ(recorded["network_view"]["region"], (std::vector<int>{291, 0, 658, 376}));
  const Intrinsics k = view.to_network(clip.intrinsics);
  EXPECT_NEAR(recorded["clip_intrinsics"]["fx"].get<double>(), 718.856 * 98 / 658, 1e-3);
  EXPECT_NEAR(recorded["clip_intrinsics"]["cx"].get<double>(), (607.1928 - 291 + 0.5) * 98 / 658 - 0.5, 1e-3);
  EXPECT_NEAR(recorded["clip_intrinsics"]["cy"].get<double>(), k.cy, 1e-4);

  // The network saw the crop: the prediction's image is the crop resized, not the frame squashed.
  cv::Mat crop;
  cv::resize(clip.frames[1](cv::Rect(291, 0, 658, 376)), crop, cv::Size(98, 56), 0, 0, cv::INTER_AREA);
  ASSERT_TRUE(crop.isContinuous());
  EXPECT_EQ(p.frames[1].image, std::vector<uint8_t>(crop.data, crop.data + 98 * 56 * 3));

  // Fusion colours from the clip go through the same crop (the view recorded in the prediction).
  std::vector<std::vector<uint8_t>> images;
  for (auto& f : p.frames) images.push_back(std::exchange(f.image, {}));
  EXPECT_EQ(fusion::attach_clip_images(p, clip), 2);  // the future frames 3 and 4 lie past the clip
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(p.frames[i].image, images[i]) << "frame " << i;
  for (auto& f : p.frames) f.image.clear();
  Clip other;  // frames of another size than the prediction's source
  other.fps = 10;
  other.add(cv::Mat(540, 960, CV_8UC3, cv::Scalar::all(0)), 0);
  EXPECT_THROW(fusion::attach_clip_images(p, other), Error);
}

TEST(ModelClipTime, PaddedFramesHaveNoConfidenceOnTheBars) {
  const fs::path dir = test::scratch_dir("clip_time_pad");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "lfg.safetensors", true));
  PredictOptions options = tiny_options({98, 56});
  options.aspect = AspectMode::Pad;
  options.future = 0;
  const NetworkView view = predictor.network_view(1241, 376, options);
  EXPECT_EQ(view.region, cv::Rect(0, -166, 1241, 709));  // round(1241 * 56/98) = 709 high, centred
  const Prediction p = predictor.predict(kitti_sized_clip(3), options);
  const PredictedFrame& f = p.frames[0];
  int bar_rows = 0;
  for (int y = 0; y < 56; ++y) {
    const bool bar = view.is_padding(49, y);
    bar_rows += bar;
    for (int x = 0; x < 98; ++x) {
      const float c = f.confidence[static_cast<size_t>(y) * 98 + x];
      if (bar) ASSERT_EQ(c, 0.0f) << x << "," << y;
      else ASSERT_GT(c, 0.0f) << x << "," << y;
    }
  }
  EXPECT_EQ(bar_rows, 2 * 13);  // 166 / 167 source rows at 56/709 = 13.1 / 13.2 network rows each
  EXPECT_EQ(f.image[(5 * 98 + 49) * 3], 0);  // black
}

TEST(ModelClipTime, Pi3SizeRuleKeepsTheWholeFrame) {
  const fs::path dir = test::scratch_dir("clip_time_pi3");
  Predictor predictor = Predictor::load(test::write_tiny_model(dir / "pi3.safetensors", false));
  const NetworkView rule = predictor.network_view(1241, 376, PredictOptions{});
  EXPECT_EQ(rule.kind, NetworkView::Kind::Whole);
  EXPECT_EQ(rule.region, cv::Rect(0, 0, 1241, 376));
  EXPECT_EQ(InputSize({rule.width, rule.height}), pi3_input_size(1241, 376));
  // An explicit size of another aspect is cropped for pi3 as for any fixed size.
  EXPECT_EQ(predictor.network_view(1241, 376, tiny_options({98, 56})).kind, NetworkView::Kind::Crop);
}

}  // namespace
}  // namespace lfg
