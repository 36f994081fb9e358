// The pipeline on a synthetic clip, with a model that answers with the synthetic world's ground truth:
// each stage runs once and in order from whatever the input is, a cancel during prediction stops
// between windows, and the windows reach the caller in order while the clip is still predicted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/partial_pace.h"
#include "pipeline/pipeline.h"
#include "recon/error.h"
#include "recon/model/preprocess.h"
#include "recon/semantics.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"
#include "tests/pipeline/synthetic_run.h"

namespace lfg::pipeline {
namespace {
namespace fs = std::filesystem;

std::vector<Stage> stages_of(Input input, const Options& options, WindowPredictor* model = nullptr) {
  std::vector<Stage> seen;
  Callbacks callbacks;
  callbacks.on_stage = [&](Stage s) { seen.push_back(s); };
  run(std::move(input), options, model ? given(*model) : LoadModel{}, callbacks);
  return seen;
}

TEST(Pipeline, EveryStageRunsOnceFromAClipToItsExports) {
  SyntheticClip clip("pipeline_stages");
  GroundTruthModel model(clip.synth.gt);
  Options o = clip.options();
  o.scene_dir = clip.dir / "out";
  o.prediction_file = o.scene_dir / "prediction.npz";
  o.predict.cache_dir = o.scene_dir / "prediction.cache";
  fs::create_directories(o.predict.cache_dir);
  o.remove_cache_when_done = true;
  const std::vector<Stage> expected{Stage::Decode, Stage::Predict, Stage::Refine, Stage::Fuse, Stage::Splats, Stage::Export};
  EXPECT_EQ(stages_of(Input::clip_file(clip.frames), o, &model), expected);
  EXPECT_EQ(model.runs, 1);
  for (const char* name : {"prediction.npz", "scene.json", "scene.npz", "fusion_report.json", "splats_static.ply"})
    EXPECT_TRUE(fs::exists(o.scene_dir / name)) << name;
  EXPECT_FALSE(fs::exists(o.predict.cache_dir)) << "the cache goes once everything is written";
}

TEST(Pipeline, EachInputEntersAtItsOwnStageAndStopsAtTheLastAsked) {
  SyntheticClip clip("pipeline_inputs");
  GroundTruthModel model(clip.synth.gt);
  Options o = clip.options();
  o.last = Stage::Refine;
  EXPECT_EQ(stages_of(Input::clip_file(clip.frames), o, &model),
            (std::vector<Stage>{Stage::Decode, Stage::Predict, Stage::Refine}));
  Clip decoded;
  for (int i = 0; i < 7; ++i) decoded.add(clip.synth.frames[i], i);
  decoded.fps = 10;
  EXPECT_EQ(stages_of(Input::decoded(decoded), o, &model), (std::vector<Stage>{Stage::Predict, Stage::Refine}));
  EXPECT_EQ(model.runs, 2);

  o.last = Stage::Export;
  o.scene_dir = clip.dir / "scene";
  EXPECT_EQ(stages_of(Input::predicted(clip.synth.gt, "gt"), o),
            (std::vector<Stage>{Stage::Decode, Stage::Refine, Stage::Fuse, Stage::Splats, Stage::Export}));
  // A scene folder is read, not fused again; a scene in memory with its splats is only exported.
  EXPECT_EQ(stages_of(Input::scene_folder(o.scene_dir), o), (std::vector<Stage>{Stage::Decode, Stage::Splats}));
  const Result folder = run(Input::scene_folder(o.scene_dir), o);
  auto scene = std::make_shared<const Scene4D>(folder.scene);
  auto splats = std::make_shared<const splat::GaussianScene>(folder.splats);
  o.scene_dir = clip.dir / "again";
  EXPECT_EQ(stages_of(Input::fused(scene, "memory", splats), o), (std::vector<Stage>{Stage::Export}));
  EXPECT_EQ(stages_of(Input::fused(scene, "memory"), o), (std::vector<Stage>{Stage::Splats, Stage::Export}));
  EXPECT_TRUE(fs::exists(o.scene_dir / "splats_static.ply"));
}

TEST(Pipeline, AClipWithoutAModelIsAnErrorNamingIt) {
  SyntheticClip clip("pipeline_no_model", 3);
  const std::string message = test::expect_file_error([&] { run(Input::clip_file(clip.frames), clip.options()); },
                                                      clip.frames.string());
  EXPECT_NE(message.find("needs a model"), std::string::npos) << message;
}

TEST(Pipeline, ACancelDuringPredictionStopsBetweenWindowsAndRunsNoLaterStage) {
  SyntheticClip clip("pipeline_cancel", 11);  // windows start at frames 0, 2, 4, 6, 8
  GroundTruthModel model(clip.synth.gt);
  Progress progress;
  std::vector<int> done;
  std::vector<Stage> seen;
  Callbacks callbacks;
  callbacks.progress = &progress;
  callbacks.on_stage = [&](Stage s) { seen.push_back(s); };
  callbacks.on_window = [&](int d, int total) {
    done.push_back(d);
    EXPECT_EQ(total, 5);
    if (d == 2) progress.cancel();
  };
  EXPECT_THROW(run(Input::clip_file(clip.frames), clip.options(), given(model), callbacks), Cancelled);
  EXPECT_EQ(done, (std::vector<int>{1, 2})) << "the model stops at the next window";
  EXPECT_EQ(seen, (std::vector<Stage>{Stage::Decode, Stage::Predict}));
}

TEST(Pipeline, WindowsReachTheCallerInOrderWhileTheClipIsPredicted) {
  SyntheticClip clip("pipeline_partial", 11);
  GroundTruthModel model(clip.synth.gt);
  std::vector<int> done;
  std::vector<size_t> partial_cameras;
  Clip decoded;
  Callbacks callbacks;
  callbacks.on_decoded = [&](const Clip& frames) { decoded = frames; };
  callbacks.on_window = [&](int d, int) { done.push_back(d); };
  callbacks.on_partial = [&](std::shared_ptr<const PartialScene> p) { partial_cameras.push_back(p->scene.cameras.size()); };
  Options o = clip.options();
  o.last = Stage::Splats;
  const Result r = run(Input::clip_file(clip.frames), o, given(model), callbacks);
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(decoded.size(), 11u) << "every decoded frame, before the first window";
  // The first partial scene is the first window's 3 frames (the model is quicker than the pace).
  ASSERT_FALSE(partial_cameras.empty());
  EXPECT_EQ(partial_cameras.front(), 3u);
  EXPECT_TRUE(std::is_sorted(partial_cameras.begin(), partial_cameras.end()));
  EXPECT_EQ(r.scene.cameras.size(), 11u);
}

// A segmenter that calls everything road, and counts what it was shown.
class RoadSegmenter final : public FrameSegmenter {
 public:
  InputSize input_size() const override { return {64, 32}; }
  std::vector<float> probabilities(const cv::Mat& rgb, int width, int height) override {
    shown.push_back({rgb.cols, rgb.rows});
    std::vector<float> p(static_cast<size_t>(width) * height * kNumClasses, 0.0f);
    for (size_t i = 0; i < p.size(); i += kNumClasses) p[i + static_cast<int>(SemanticClass::Road)] = 1;
    return p;
  }
  std::vector<InputSize> shown;
};

TEST(Pipeline, TeacherSemanticsReplaceTheObservedFramesOncePerSourceFrame) {
  SyntheticClip clip("pipeline_teacher", 7);  // windows of frames 0-2, 2-4, 4-6: 9 observed frames, 7 source frames
  GroundTruthModel model(clip.synth.gt);
  RoadSegmenter teacher;
  Options o = clip.options();
  o.last = Stage::Predict;
  o.semantics = Semantics::Teacher;
  const Result r = run(Input::clip_file(clip.frames), o, {given(model), given(teacher)});
  ASSERT_EQ(teacher.shown.size(), 7u) << "once per source frame, whichever windows share it";
  for (const InputSize& s : teacher.shown) EXPECT_EQ(s, (InputSize{64, 32})) << "the network's view at the teacher's size";
  ASSERT_EQ(r.prediction.frames.size(), 9u);
  for (const PredictedFrame& f : r.prediction.frames)
    for (size_t i = 0; i < r.prediction.pixels(); i += 97) EXPECT_EQ(f.label(i), static_cast<uint8_t>(SemanticClass::Road));
  EXPECT_EQ(nlohmann::json::parse(r.prediction.options)["semantics"], "teacher");
  // The model's own semantics stay with Semantics::Model, and a teacher run without a segmenter is named.
  o.semantics = Semantics::Model;
  EXPECT_NE(run(Input::clip_file(clip.frames), o, given(model)).prediction.frames[0].label(0),
            static_cast<uint8_t>(SemanticClass::Road));
  o.semantics = Semantics::Teacher;
  test::expect_file_error([&] { run(Input::clip_file(clip.frames), o, given(model)); }, clip.frames.string());
}

// --depth road in the predict stage: a model that squeezes the far scene near gets the synthetic
// world's road back from the plane (recon/fusion/road_depth.h has the known answers in detail); a
// prediction without semantics is an error naming the clip.
TEST(Pipeline, RoadDepthPutsTheObservedRoadOnItsPlane) {
  SyntheticClip clip("pipeline_road_depth", 7);
  Prediction squeezed = clip.synth.gt;
  for (PredictedFrame& f : squeezed.frames) {
    for (size_t i = 0; i < squeezed.pixels(); ++i) {
      const float z = f.local_points[i * 3 + 2], s = z <= 8 ? 1.0f : std::sqrt(8 / z);
      for (int c = 0; c < 3; ++c) f.local_points[i * 3 + c] *= s;
    }
    update_world_points(f);
  }
  GroundTruthModel model(squeezed);
  Options o = clip.options();
  o.last = Stage::Predict;
  auto road_error = [&](const Prediction& p) {
    std::vector<double> errors;
    for (const PredictedFrame& f : p.frames) {
      const PredictedFrame& truth = clip.synth.gt.frames[f.frame_index];
      for (size_t i = 0; i < p.pixels(); ++i)
        if (truth.label(i) == static_cast<uint8_t>(SemanticClass::Road) && truth.depth(i) > 12)
          errors.push_back(std::abs(f.depth(i) - truth.depth(i)) / truth.depth(i));
    }
    EXPECT_GT(errors.size(), 500u);
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return errors[errors.size() / 2];
  };
  EXPECT_GT(road_error(run(Input::clip_file(clip.frames), o, given(model)).prediction), 0.1);
  o.depth = Depth::Road;
  const Result r = run(Input::clip_file(clip.frames), o, given(model));
  EXPECT_LT(road_error(r.prediction), 0.01);
  EXPECT_EQ(nlohmann::json::parse(r.prediction.options)["depth"], "road");

  for (PredictedFrame& f : squeezed.frames) f.semantics.clear();
  GroundTruthModel blind(squeezed);
  test::expect_file_error([&] { run(Input::clip_file(clip.frames), o, given(blind)); }, clip.frames.string());
}

TEST(PartialPace, TheFirstAtOnceThenEveryGapOrFourFusionTimes) {
  using Clock = PartialPace::Clock;
  const Clock::time_point t0{};
  PartialPace pace(1.0);
  EXPECT_TRUE(pace.due(t0));
  pace.took(0.1, t0);
  EXPECT_FALSE(pace.due(t0 + std::chrono::milliseconds(900)));
  EXPECT_TRUE(pace.due(t0 + std::chrono::milliseconds(1000)));
  pace.took(0.5, t0);  // a slow fusion: wait 4 x 0.5 s
  EXPECT_FALSE(pace.due(t0 + std::chrono::milliseconds(1900)));
  EXPECT_TRUE(pace.due(t0 + std::chrono::milliseconds(2000)));
}

}  // namespace
}  // namespace lfg::pipeline
