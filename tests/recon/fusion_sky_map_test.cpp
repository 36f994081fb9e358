// The sky map (recon/fusion/sky_map.h): its convention's known directions, a turned camera's sky pixels
// landing at their world directions with their colours and no pinholes (and carried up to the zenith),
// and the segmenter's edge left out.
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Geometry>

#include "recon/fusion/sky_map.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

constexpr uint8_t kSky = static_cast<uint8_t>(SemanticClass::Sky);

// A smooth colour of each world direction: what a sky at infinity looks like from anywhere.
cv::Vec3b sky_colour(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = direction.normalized();
  const double azimuth = std::atan2(d.x(), d.z()), elevation = std::asin(-d.y());
  return {cv::saturate_cast<uint8_t>(128 + 100 * std::sin(azimuth)), cv::saturate_cast<uint8_t>(60 + 200 * elevation),
          200};
}

Eigen::Vector3d texel_direction(double col, double row, int width, int height) {
  const double azimuth = (col + 0.5) / width * 2 * M_PI - M_PI, elevation = M_PI / 2 - (row + 0.5) / height * M_PI;
  return {std::cos(elevation) * std::sin(azimuth), -std::sin(elevation), std::cos(elevation) * std::cos(azimuth)};
}

TEST(SkyMap, TexelsFollowTheMapConvention) {
  const int w = 360, h = 180;
  auto near = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() < 1e-9; };
  EXPECT_TRUE(near(sky_texel({0, 0, 1}, w, h), {180, 90}));    // the first camera's forward: the centre
  EXPECT_TRUE(near(sky_texel({1, 0, 0}, w, h), {270, 90}));    // its right: a quarter turn on
  EXPECT_TRUE(near(sky_texel({-1, 0, 0}, w, h), {90, 90}));
  EXPECT_TRUE(near(sky_texel({0, -3, 0}, w, h), {180, 0}));    // straight up: row 0
  EXPECT_TRUE(near(sky_texel({0, 1, 1}, w, h), {180, 135}));   // 45 degrees down
  EXPECT_TRUE(near(sky_texel({0, 0, -1}, w, h), {360, 90}));   // straight behind: the seam
}

TEST(SkyMap, ATurnedCamerasSkyLandsAtItsWorldDirectionsWithoutPinholes) {
  const int w = 160, h = 100;
  const Intrinsics k{80, 80, 79.5f, 49.5f};
  // Turned 30 degrees right and pitched 8 degrees up; the top 40 rows are sky.
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  pose.topLeftCorner<3, 3>() = (Eigen::AngleAxisf(30 * M_PI / 180, Eigen::Vector3f::UnitY()) *
                                Eigen::AngleAxisf(8 * M_PI / 180, Eigen::Vector3f::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>().cast<double>();
  std::vector<uint8_t> image(3 * w * h), labels(w * h, static_cast<uint8_t>(SemanticClass::Background));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const cv::Vec3b c = sky_colour(r * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1));
      std::copy(c.val, c.val + 3, &image[3 * (v * w + u)]);
      if (v < 40) labels[v * w + u] = kSky;
    }
  SkyMapBuilder builder(k);
  builder.add(image.data(), labels.data(), w, h, k, pose);
  EXPECT_EQ(builder.frames(), 1);
  const cv::Mat map = builder.finish();
  ASSERT_EQ(map.type(), CV_8UC4);
  EXPECT_EQ(map.cols, 2 * map.rows);
  EXPECT_NEAR(map.cols, 2 * M_PI * 40, 2);  // half the frame's 80 pixels a radian
  int seen = 0, inside = 0, holes = 0, above = 0, edge = 0;
  for (int col = 0; col < map.cols; ++col) {
    int top = -1;  // the column's first texel seen by the frame
    for (int row = 0; row < map.rows; ++row) {
      const Eigen::Vector3d d = texel_direction(col, row, map.cols, map.rows);
      const Eigen::Vector3d c = r.transpose() * d;  // camera frame
      const double u = c.z() > 0 ? k.fx * c.x() / c.z() + k.cx : -1e9, v = c.z() > 0 ? k.fy * c.y() / c.z() + k.cy : -1e9;
      const cv::Vec4b t = map.at<cv::Vec4b>(row, col);
      // Seen by the frame's eroded sky (rows 1..38, columns 1..158), give or take the texel's size.
      const bool in_view = u > -2 && u < w + 1 && v > -2 && v < 41;
      if (t[3] > 0 && t[3] < 255) {
        // The fading edge: premultiplied, within its few texels of the map's empty part.
        ++edge;
        for (int ch = 0; ch < 3; ++ch) EXPECT_LE(t[ch], t[3]) << col << "," << row;
      } else if (t[3] && in_view) {
        ++seen;
        if (top < 0) top = row;
        // At the frame's top edge a texel may be one carried up from the texel below: a texel's step more.
        const cv::Vec3b want = sky_colour(d);
        const int tolerance = v < 2 ? 7 : 4;
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(t[ch], want[ch], tolerance) << col << "," << row << " channel " << ch;
      } else if (t[3]) {
        // Filled but not seen: above the column's seen sky, carried up (checked below).
        EXPECT_LT(v, 0) << col << "," << row << " at pixel " << u << "," << v;
      } else {
        EXPECT_EQ(t, cv::Vec4b(0, 0, 0, 0));
      }
      // Well inside the eroded sky: every texel there caught pixels.
      if (u > 3 && u < w - 4 && v > 3 && v < 36) ++inside, holes += !t[3];
    }
    if (top < 0) {  // a column the frame saw no sky in holds at most the edge's fade
      for (int row = 0; row < map.rows; ++row) EXPECT_LT(map.at<cv::Vec4b>(row, col)[3], 255) << col << "," << row;
      continue;
    }
    for (int row = 0; row < top; ++row, ++above)
      if (map.at<cv::Vec4b>(top, col)[3] == 255 && map.at<cv::Vec4b>(row, col)[3] == 255)
        EXPECT_EQ(map.at<cv::Vec4b>(row, col), map.at<cv::Vec4b>(top, col)) << "up to the zenith, column " << col;
  }
  EXPECT_GT(inside, 700);  // about 76 x 11 texels
  EXPECT_EQ(holes, 0);
  EXPECT_GE(seen, inside);
  EXPECT_GT(above, 76 * 30);  // the frame sees up to about 40 degrees: some 35 rows up to the zenith per column
  EXPECT_GT(edge, 100);  // the edge fades
}

TEST(SkyMap, TheSegmentersEdgeStaysOutAndNoSkyIsNoMap) {
  const int w = 64, h = 40;
  const Intrinsics k{40, 40, 31.5f, 19.5f};
  std::vector<uint8_t> image(3 * w * h, 90), labels(w * h, static_cast<uint8_t>(SemanticClass::Background));
  for (int u = 0; u < w; ++u) labels[10 * w + u] = kSky;  // a one-pixel line of "sky": all edge
  SkyMapBuilder builder(k);
  builder.add(image.data(), labels.data(), w, h, k, Eigen::Matrix4f::Identity());
  EXPECT_EQ(builder.frames(), 0);
  EXPECT_TRUE(builder.finish().empty());
}

}  // namespace
}  // namespace lfg::fusion
