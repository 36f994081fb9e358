// The frame panel's picture: the input frame with the semantic, motion, depth or confidence map blended
// over it at half opacity, the prediction's maps upsampled to the image's size, and the right
// prediction frame found behind a camera (a predicted frame by its window).
#include <gtest/gtest.h>

#include "render/color_maps.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "ui/frame_overlay.h"

namespace lfg::ui {
namespace {

cv::Vec3b blend(const cv::Vec3b& image, const render::Rgb8& map) {
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) out[c] = cv::saturate_cast<uchar>(0.5 * image[c] + 0.5 * map[c]);
  return out;
}

void expect_near(const cv::Vec3b& got, const cv::Vec3b& want, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1) << what << " channel " << c;
}

struct Fixture {
  std::pair<Scene4D, Prediction> sp = test::two_window_scene_with_maps({60, 120, 180});
  const SceneCamera& cam() const { return sp.first.cameras[1]; }
  const PredictedFrame* frame() const { return find_predicted_frame(sp.second, cam()); }
  cv::Mat picture(FrameOverlay o) const { return frame_picture(cam(), frame(), sp.second.width, sp.second.height, o); }
};

TEST(UiFrameOverlay, EachOverlayBlendsItsMapOverTheImage) {
  const Fixture f;
  ASSERT_NE(f.frame(), nullptr);
  const cv::Vec3b image(60, 120, 180);
  const test::HalvesMaps m;
  // The image is 160x96 and the maps 16x8: a pixel in the middle of each half, away from the top-left
  // pixel's invalid depth.
  const cv::Point left(40, 60), right(120, 60);
  auto at = [](const cv::Mat& p, cv::Point q) { return p.at<cv::Vec3b>(q); };

  const cv::Mat none = f.picture(FrameOverlay::None);
  ASSERT_EQ(none.size(), cv::Size(160, 96));
  expect_near(at(none, left), image, "none");

  const cv::Mat semantic = f.picture(FrameOverlay::Semantic);
  ASSERT_EQ(semantic.size(), cv::Size(160, 96));
  expect_near(at(semantic, left), blend(image, render::class_color(m.left_class)), "semantic left");
  expect_near(at(semantic, right), blend(image, render::class_color(m.right_class)), "semantic right");

  const cv::Mat motion = f.picture(FrameOverlay::Motion);
  expect_near(at(motion, left), blend(image, render::magma(m.left_motion)), "motion left");
  expect_near(at(motion, right), blend(image, render::magma(m.right_motion)), "motion right");

  const cv::Mat confidence = f.picture(FrameOverlay::Confidence);
  expect_near(at(confidence, left), blend(image, render::magma(m.left_confidence)), "confidence left");
  expect_near(at(confidence, right), blend(image, render::magma(m.right_confidence)), "confidence right");

  // Depth runs from the frame's 2nd to its 98th percentile: the near half at 0, the far half at 1, and
  // the invalid top-left map pixel (10x12 image pixels) black.
  const cv::Mat depth = f.picture(FrameOverlay::Depth);
  expect_near(at(depth, left), blend(image, render::turbo(0)), "depth near");
  expect_near(at(depth, right), blend(image, render::turbo(1)), "depth far");
  expect_near(at(depth, {3, 3}), blend(image, {0, 0, 0}), "depth invalid");
}

TEST(UiFrameOverlay, WithoutAnImageTheMapAloneAtThePredictionsSize) {
  Fixture f;
  SceneCamera cam = f.cam();
  cam.image = cv::Mat();
  const cv::Mat map = frame_picture(cam, f.frame(), 16, 8, FrameOverlay::Semantic);
  ASSERT_EQ(map.size(), cv::Size(16, 8));
  const auto c = render::class_color(test::HalvesMaps{}.right_class);
  EXPECT_EQ(map.at<cv::Vec3b>(4, 12), cv::Vec3b(c[0], c[1], c[2]));
  EXPECT_TRUE(frame_picture(cam, f.frame(), 16, 8, FrameOverlay::None).empty());
  EXPECT_TRUE(frame_picture(cam, nullptr, 16, 8, FrameOverlay::Semantic).empty());
}

TEST(UiFrameOverlay, AMissingMapLeavesTheImageAlone) {
  Fixture f;
  PredictedFrame frame = *f.frame();
  frame.semantics.clear();  // a model without a semantic head
  const cv::Mat p = frame_picture(f.cam(), &frame, 16, 8, FrameOverlay::Semantic);
  expect_near(p.at<cv::Vec3b>(60, 40), cv::Vec3b(60, 120, 180), "no semantics");
}

TEST(UiFrameOverlay, PredictedFramesAreFoundByTheirWindow) {
  const Fixture f;
  const Scene4D& scene = f.sp.first;
  // Frame 3 is observed in window 1 and predicted by window 0: three cameras, three distinct frames.
  const SceneCamera& observed = scene.cameras[3];
  const SceneCamera& predicted = scene.cameras[4];
  ASSERT_EQ(observed.frame_index, predicted.frame_index);
  const PredictedFrame* a = find_predicted_frame(f.sp.second, observed);
  const PredictedFrame* b = find_predicted_frame(f.sp.second, predicted);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_FALSE(a->is_future);
  EXPECT_TRUE(b->is_future);
  EXPECT_EQ(b->window, 0);
  SceneCamera other_window = predicted;
  other_window.window = 5;
  EXPECT_EQ(find_predicted_frame(f.sp.second, other_window), nullptr);
}

}  // namespace
}  // namespace lfg::ui
