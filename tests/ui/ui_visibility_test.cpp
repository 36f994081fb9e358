// What the 3D view shows at the cursor: latest frame, predicted frames with their source, instances
// within their lifetime; and the layer filters.
#include <gtest/gtest.h>

#include "recon/scene_at_time.h"
#include "render/layer_options.h"
#include "tests/ui/ui_synthetic_scene.h"

namespace lfg::ui {
namespace {

TEST(UiVisibility, LatestFrameAtTheCursor) {
  const Scene4D scene = test::make_two_window_scene();
  const VisibleAt before = visible_at(scene, -0.5, FramePreference::Observed, 0.1);
  EXPECT_EQ(before.camera, -1);
  EXPECT_EQ(before.dynamic_frame, -1);
  EXPECT_TRUE(before.instances.empty());

  const VisibleAt mid = visible_at(scene, 0.25, FramePreference::Observed, 0.1);
  EXPECT_EQ(mid.camera, 2);
  EXPECT_EQ(scene.dynamic_frames[mid.dynamic_frame].frame_index, 2);
  EXPECT_FALSE(mid.is_future);
  EXPECT_EQ(mid.predicted_from, -1);
}

TEST(UiVisibility, PredictedFrameShowsWithItsSource) {
  const Scene4D scene = test::make_two_window_scene();
  const VisibleAt observed = visible_at(scene, 0.4, FramePreference::Observed, 0.1);
  EXPECT_FALSE(observed.is_future);
  EXPECT_EQ(scene.cameras[observed.camera].window, 1);
  const VisibleAt predicted = visible_at(scene, 0.4, FramePreference::Predicted, 0.1);
  EXPECT_TRUE(predicted.is_future);
  EXPECT_EQ(predicted.predicted_from, 2);
  EXPECT_EQ(scene.cameras[predicted.camera].window, 0);
  EXPECT_TRUE(scene.dynamic_frames[predicted.dynamic_frame].is_future);
  // Past the last observed frame predictions show whatever the preference.
  const VisibleAt future = visible_at(scene, 0.75, FramePreference::Observed, 0.1);
  EXPECT_TRUE(future.is_future);
  EXPECT_EQ(scene.cameras[future.camera].frame_index, 7);
  EXPECT_EQ(future.predicted_from, 5);
}

TEST(UiVisibility, InstancesShowWithinTheirLifetime) {
  const Scene4D scene = test::make_two_window_scene();
  EXPECT_TRUE(visible_at(scene, 0.05, FramePreference::Observed, 0.1).instances.empty());
  const auto at = visible_at(scene, 0.25, FramePreference::Observed, 0.1).instances;
  ASSERT_EQ(at.size(), 1u);
  EXPECT_EQ(at[0].instance, 0);
  EXPECT_EQ(at[0].pose, 1);  // pose at 0.2
  const auto held = visible_at(scene, 0.39, FramePreference::Observed, 0.1).instances;
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(held[0].pose, 2);  // the last pose during its frame period
  EXPECT_TRUE(visible_at(scene, 0.41, FramePreference::Observed, 0.1).instances.empty());
}

TEST(UiLayerOptions, ConfidenceThresholdAndHiddenClasses) {
  render::LayerOptions layers;
  EXPECT_FALSE(layers.shows(5, 0.9f)) << "sky is hidden by default";
  EXPECT_TRUE(layers.shows(6, 0.0f));
  layers.hidden_classes.reset();
  EXPECT_TRUE(layers.shows(5, 0.0f));
  layers.confidence_threshold = 0.5f;
  EXPECT_FALSE(layers.shows(0, 0.49f));
  EXPECT_TRUE(layers.shows(0, 0.5f));
  layers.hidden_classes.set(static_cast<int>(SemanticClass::Sky));
  EXPECT_FALSE(layers.shows(5, 0.9f));
  EXPECT_TRUE(layers.shows(6, 0.9f));

  const Scene4D scene = test::make_two_window_scene();
  size_t shown = 0;
  for (size_t i = 0; i < scene.static_cloud.size(); ++i)
    shown += layers.shows(scene.static_cloud.label[i], scene.static_cloud.confidence[i]);
  // Confidence i*0.04 >= 0.5 for i >= 13 (12 points); of those, i % 7 == 5 for i = 19 only.
  EXPECT_EQ(shown, 11u);

  render::LayerOptions other = layers;
  other.point_size = 9;
  EXPECT_TRUE(layers.same_filter(other));
  other.hidden_classes.reset();
  EXPECT_FALSE(layers.same_filter(other));
}

}  // namespace
}  // namespace lfg::ui
