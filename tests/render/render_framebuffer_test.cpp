// Copying a framebuffer keeps colour and depth: what the viewer relies on to reuse the image of the
// static layers and draw the moving ones over it.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "render/framebuffer.h"
#include "tests/render/render_test_support.h"

namespace lfg::render {
namespace {

using test::kHeight;
using test::kWidth;

TEST(RenderFramebuffer, CopyKeepsColourAndDepth) {
  Renderer& r = test::test_renderer();
  const Camera cam = test::test_camera({0, 0, 0}, 0, 0, 5);  // eye at z = -5
  SceneLayers wall;
  wall.background = {0, 0, 0, 1};
  PointLayer points;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      points.positions.push_back({i * 0.02f, j * 0.02f, 0});
      points.colors.push_back({0, 255, 0});
    }
  points.point_size_px = 4;
  wall.points.push_back(points);
  Framebuffer drawn(kWidth, kHeight), copy(kWidth, kHeight);
  r.set_layers(wall);
  drawn.bind();
  r.draw(cam, {0, 0, kWidth, kHeight});
  drawn.copy_to(copy);
  // Over the copy, without clearing: a red point behind the wall is hidden by the copied depth, one in
  // front of it shows.
  SceneLayers over;
  PointLayer behind, in_front;
  behind.positions = {{0, 0, 1}};
  behind.colors = {{255, 0, 0}};
  behind.point_size_px = 6;
  in_front = behind;
  in_front.positions = {{0.2f, 0, -1}};
  over.points = {behind, in_front};
  r.set_layers(over);
  r.draw(cam, {0, 0, kWidth, kHeight}, {false});
  const cv::Mat image = copy.read_rgba();
  EXPECT_EQ(image.at<cv::Vec4b>(kHeight / 2, kWidth / 2), cv::Vec4b(0, 255, 0, 255));
  const auto px = cam.project({0.2f, 0, -1});
  ASSERT_TRUE(px);
  EXPECT_EQ(image.at<cv::Vec4b>(static_cast<int>(std::lround(px->y())), static_cast<int>(std::lround(px->x()))),
            cv::Vec4b(255, 0, 0, 255));
  EXPECT_EQ(drawn.read_rgba().at<cv::Vec4b>(kHeight / 2, kWidth / 2), cv::Vec4b(0, 255, 0, 255));
  Framebuffer other_size(kWidth / 2, kHeight);
  EXPECT_THROW(drawn.copy_to(other_size), lfg::Error);
}

}  // namespace
}  // namespace lfg::render
