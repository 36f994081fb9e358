// The sky pass draws the scene's sky map (recon/fusion/sky_map.h's convention) at each pixel's world
// direction: the GL shader and the C++ map builder agree on the projection, a map's empty texels leave
// the background, and a viewport away from the window's corner draws the same picture.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "recon/fusion/sky_map.h"
#include "render/framebuffer.h"
#include "tests/render/render_test_support.h"

namespace lfg::render {
namespace {

using test::kHeight;
using test::kWidth;

cv::Vec3b sky_colour(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = direction.normalized();
  const double azimuth = std::atan2(d.x(), d.z()), elevation = std::asin(-d.y());
  return {cv::saturate_cast<uint8_t>(128 + 100 * std::sin(azimuth)), cv::saturate_cast<uint8_t>(60 + 200 * elevation),
          200};
}

TEST(RenderSky, EachPixelShowsTheMapAtItsWorldDirection) {
  // The upper half of the world's directions, each texel the colour of its centre; the lower half empty.
  const int mw = 720, mh = 360;
  cv::Mat map(mh, mw, CV_8UC4, cv::Scalar::all(0));
  for (int row = 0; row < mh / 2; ++row)
    for (int col = 0; col < mw; ++col) {
      const double azimuth = (col + 0.5) / mw * 2 * M_PI - M_PI, elevation = M_PI / 2 - (row + 0.5) / mh * M_PI;
      const Eigen::Vector3d d(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation),
                              std::cos(elevation) * std::cos(azimuth));
      const Eigen::Vector2d texel = fusion::sky_texel(d, mw, mh);
      ASSERT_NEAR(texel.x(), col + 0.5, 1e-6);
      ASSERT_NEAR(texel.y(), row + 0.5, 1e-6);
      const cv::Vec3b c = sky_colour(d);
      map.at<cv::Vec4b>(row, col) = {c[0], c[1], c[2], 255};
    }
  Camera cam;
  cam.width = kWidth;
  cam.height = kHeight;
  cam.intrinsics = intrinsics_from_fov(60, kWidth, kHeight);
  // Turned 25 degrees right and 10 degrees up: the horizon crosses the picture.
  cam.cam_to_world.topLeftCorner<3, 3>() = (Eigen::AngleAxisf(25 * M_PI / 180, Eigen::Vector3f::UnitY()) *
                                            Eigen::AngleAxisf(10 * M_PI / 180, Eigen::Vector3f::UnitX()))
                                               .toRotationMatrix();
  cam.cam_to_world.topRightCorner<3, 1>() = Eigen::Vector3f(4, -2, 30);  // the sky is at infinity: no matter
  SceneLayers layers;
  layers.sky = map;
  layers.background = {0, 0, 0, 0};
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  const cv::Mat image = r.render_image(cam);

  const Eigen::Matrix3d ray = (cam.cam_to_world.topLeftCorner<3, 3>() * cam.intrinsics.matrix().inverse()).cast<double>();
  int sky = 0, ground = 0;
  for (int v = 0; v < kHeight; v += 3)
    for (int u = 0; u < kWidth; u += 3) {
      const Eigen::Vector3d d = (ray * Eigen::Vector3d(u, v, 1)).normalized();
      const double elevation_deg = std::asin(-d.y()) * 180 / M_PI;
      const cv::Vec4b px = image.at<cv::Vec4b>(v, u);
      if (elevation_deg > 1) {
        ++sky;
        const cv::Vec3b want = sky_colour(d);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(px[ch], want[ch], 3) << "pixel " << u << "," << v << " channel " << ch;
        EXPECT_EQ(px[3], 255);
      } else if (elevation_deg < -1) {
        ++ground;
        EXPECT_EQ(px, cv::Vec4b(0, 0, 0, 0)) << "pixel " << u << "," << v;
      }
    }
  EXPECT_GT(sky, 300);
  EXPECT_GT(ground, 100);

  // The same camera drawn into the right half of a window twice its width.
  Framebuffer wide(2 * kWidth, kHeight);
  wide.bind();
  r.draw(cam, {kWidth, 0, kWidth, kHeight});
  const cv::Mat right = wide.read_rgba()(cv::Rect(kWidth, 0, kWidth, kHeight));
  EXPECT_LE(test::compare(right, image, 1).max, 1);

  // An empty map draws nothing.
  SceneLayers none;
  none.background = {0, 0, 0, 0};
  r.set_layers(none);
  EXPECT_EQ(cv::countNonZero(r.render_image(cam).reshape(1)), 0);
}

}  // namespace
}  // namespace lfg::render
