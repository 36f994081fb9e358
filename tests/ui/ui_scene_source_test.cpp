// What the viewer holds of a scene folder: the scene, and its prediction.npz as a file read a frame
// at a time (a long clip's whole prediction does not fit in memory), whose frames give the frame panel
// the same pictures as the prediction in memory.
#include <gtest/gtest.h>

#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "ui/frame_overlay.h"
#include "ui/scene_source.h"

namespace lfg::ui {
namespace {

TEST(SceneSource, AFoldersPredictionIsReadAFrameAtATimeAndShowsTheSameMaps) {
  const auto dir = test::scratch_dir("ui_scene_source_folder");
  const auto [scene, prediction] = test::two_window_scene_with_maps();
  fusion::save_scene(scene, dir);
  save_prediction(prediction, dir / "prediction.npz");
  Progress progress;
  const LoadedScene loaded = load_input(dir, SceneLoadOptions{}, progress);
  EXPECT_FALSE(loaded.prediction.has_value()) << "the whole prediction is not loaded";
  ASSERT_TRUE(loaded.prediction_file);
  const PredictionFrames& file = *loaded.prediction_file;
  ASSERT_EQ(file.frames().size(), prediction.frames.size());
  ASSERT_FALSE(loaded.scene.cameras.empty());
  for (const SceneCamera& cam : loaded.scene.cameras) {
    const int k = predicted_frame_index(file.frames(), cam);
    ASSERT_GE(k, 0) << "camera of frame " << cam.frame_index;
    const PredictedFrame read = file.frame(static_cast<size_t>(k));
    for (const FrameOverlay overlay : {FrameOverlay::Semantic, FrameOverlay::Motion, FrameOverlay::Confidence}) {
      const cv::Mat a = frame_picture(cam, &read, file.width(), file.height(), overlay);
      const cv::Mat b = frame_picture(cam, find_predicted_frame(prediction, cam), prediction.width, prediction.height, overlay);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "frame " << cam.frame_index;
    }
  }
}

TEST(SceneSource, AFolderWithoutAPredictionHasNoMaps) {
  const auto dir = test::scratch_dir("ui_scene_source_bare");
  fusion::save_scene(test::two_window_scene_with_maps().first, dir);
  Progress progress;
  const LoadedScene loaded = load_input(dir, SceneLoadOptions{}, progress);
  EXPECT_FALSE(loaded.prediction.has_value());
  EXPECT_FALSE(loaded.prediction_file);
}

}  // namespace
}  // namespace lfg::ui
