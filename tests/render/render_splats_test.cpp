// GL splats against the CPU reference rasteriser, and blending order.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <random>

#include "render/framebuffer.h"
#include "tests/render/render_test_support.h"

namespace lfg::render {
namespace {

using test::kHeight;
using test::kWidth;

splat::Gaussian make_splat(const Eigen::Vector3f& p, const Eigen::Vector3f& scale, const Eigen::Vector3f& color,
                           float opacity, const Eigen::Quaternionf& q = Eigen::Quaternionf::Identity()) {
  splat::Gaussian g;
  g.position = p;
  g.scale = scale;
  g.color = color;
  g.opacity = opacity;
  g.rotation = q;
  return g;
}

std::vector<splat::Gaussian> random_splats(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<splat::Gaussian> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Quaternionf q = Eigen::Quaternionf(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f).normalized();
    // Colours on the 8-bit grid, as the GL path stores them.
    auto level = [&] { return std::round(u(rng) * 255) / 255; };
    out.push_back(make_splat({2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1},
                             {0.02f + 0.25f * u(rng), 0.02f + 0.25f * u(rng), 0.005f + 0.1f * u(rng)},
                             {level(), level(), level()}, 0.3f + 0.7f * u(rng), q));
  }
  return out;
}

cv::Mat to_rgba8(const cv::Mat& rgba32f) {
  cv::Mat out;
  rgba32f.convertTo(out, CV_8UC4, 255.0);
  return out;
}

cv::Mat render_splats(const std::vector<splat::Gaussian>& splats, const Camera& cam, const Eigen::Vector4f& background) {
  SceneLayers layers;
  layers.splats = splats;
  layers.background = background;
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  return r.render_image(cam);
}

TEST(RenderSplats, GlMatchesTheCpuReference) {
  const auto splats = random_splats(40, 3);
  for (float azimuth : {20.0f, 160.0f}) {
    const Camera cam = test::test_camera({0, 0, 0}, azimuth, 25, 4.5f);
    const Eigen::Vector4f background(0.1f, 0.2f, 0.3f, 1);
    const cv::Mat gl = render_splats(splats, cam, background);
    const cv::Mat cpu = to_rgba8(splat::rasterize(splats, test::pinhole_view(cam), {0.1f, 0.2f, 0.3f, 1}));
    const test::ImageDiff d = test::compare(gl, cpu, 3);
    // Stated tolerance: mean abs error <= 0.5 levels, max <= 8 (8-bit blending in GL vs float on the CPU),
    // and at most 0.5% of pixels off by more than 3.
    EXPECT_LE(d.mean, 0.5) << "azimuth " << azimuth;
    EXPECT_LE(d.max, 8) << "azimuth " << azimuth;
    EXPECT_LE(d.fraction_over, 0.005) << "azimuth " << azimuth;
    std::cout << "[ splats vs CPU ] azimuth " << azimuth << ": mean " << d.mean << ", max " << d.max << ", >3: "
              << d.fraction_over * 100 << "%\n";
    // The splats really drew something: the image is not just background.
    EXPECT_GT(test::compare(gl, to_rgba8(splat::rasterize({}, test::pinhole_view(cam), background)), 3).fraction_over, 0.1);
  }
}

TEST(RenderSplats, NearSplatCoversFarOneFromBothSides) {
  // A red splat at z = -1 and a blue one at z = +1, both opaque and large; listed far-first for the
  // first camera so input order cannot explain the result.
  const std::vector<splat::Gaussian> splats = {
      make_splat({0, 0, 1}, {0.5f, 0.5f, 0.05f}, {0, 0, 1}, 1),
      make_splat({0, 0, -1}, {0.5f, 0.5f, 0.05f}, {1, 0, 0}, 1),
  };
  const Camera front = test::test_camera({0, 0, 0}, 0, 0, 5);    // eye at z = -5: red is nearer
  const Camera back = test::test_camera({0, 0, 0}, 180, 0, 5);   // eye at z = +5: blue is nearer
  for (const bool cpu : {false, true}) {
    auto centre = [&](const Camera& cam) {
      const cv::Mat img = cpu ? to_rgba8(splat::rasterize(splats, test::pinhole_view(cam), {0, 0, 0, 1}))
                              : render_splats(splats, cam, {0, 0, 0, 1});
      return img.at<cv::Vec4b>(kHeight / 2, kWidth / 2);
    };
    const cv::Vec4b f = centre(front), b = centre(back);
    EXPECT_GT(f[0], 240) << (cpu ? "cpu" : "gl");
    EXPECT_LT(f[2], 10) << (cpu ? "cpu" : "gl");
    EXPECT_GT(b[2], 240) << (cpu ? "cpu" : "gl");
    EXPECT_LT(b[0], 10) << (cpu ? "cpu" : "gl");
  }
}

TEST(RenderSplats, MovingSplatsBlendWithStaticOnesInOneDepthOrder) {
  // A static blue splat at z = 0 stays on the GPU; a moving red one goes from behind it (z = 1) to in
  // front of it (z = -1), seen from z = -5. Only the moving splat is replaced each time.
  SceneLayers layers;
  layers.background = {0, 0, 0, 1};
  layers.splats = {make_splat({0, 0, 0}, {0.5f, 0.5f, 0.05f}, {0, 0, 1}, 1)};
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  const Camera front = test::test_camera({0, 0, 0}, 0, 0, 5);
  auto centre = [&] { return r.render_image(front).at<cv::Vec4b>(kHeight / 2, kWidth / 2); };
  const cv::Vec4b alone = centre();
  EXPECT_GT(alone[2], 240);
  r.set_dynamic_splats({make_splat({0, 0, 1}, {0.5f, 0.5f, 0.05f}, {1, 0, 0}, 1)});
  const cv::Vec4b behind = centre();
  EXPECT_GT(behind[2], 240);
  EXPECT_LT(behind[0], 10);
  r.set_dynamic_splats({make_splat({0, 0, -1}, {0.5f, 0.5f, 0.05f}, {1, 0, 0}, 1)});
  const cv::Vec4b in_front = centre();
  EXPECT_GT(in_front[0], 240);
  EXPECT_LT(in_front[2], 10);
  EXPECT_EQ(r.splat_count(), 2u);
  // More moving splats than there was room for (the buffers grow, the static splat survives the copy),
  // then none: the static splat alone again.
  std::vector<splat::Gaussian> many;
  for (int i = 0; i < 50; ++i) many.push_back(make_splat({2.0f + 0.01f * i, 0, 1}, {0.05f, 0.05f, 0.05f}, {0, 1, 0}, 1));
  r.set_dynamic_splats(many);
  EXPECT_EQ(centre(), alone);
  EXPECT_EQ(r.splat_count(), 51u);
  r.set_dynamic_splats({});
  EXPECT_EQ(centre(), alone);
}

TEST(RenderSplats, SplatsBehindOpaquePointsAreHidden) {
  SceneLayers layers;
  layers.background = {0, 0, 0, 1};
  layers.splats = {make_splat({0, 0, 1}, {0.5f, 0.5f, 0.05f}, {0, 0, 1}, 1)};
  PointLayer wall;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      wall.positions.push_back({i * 0.02f, j * 0.02f, 0});
      wall.colors.push_back({0, 255, 0});
    }
  wall.point_size_px = 4;
  layers.points.push_back(wall);
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  const cv::Vec4b centre = r.render_image(test::test_camera({0, 0, 0}, 0, 0, 5)).at<cv::Vec4b>(kHeight / 2, kWidth / 2);
  EXPECT_EQ(centre, cv::Vec4b(0, 255, 0, 255));
  const cv::Vec4b behind = r.render_image(test::test_camera({0, 0, 0}, 180, 0, 5)).at<cv::Vec4b>(kHeight / 2, kWidth / 2);
  EXPECT_GT(behind[2], 240);  // from the other side the splat is in front of the wall
}


TEST(RenderSplats, ALevelOfDetailDrawsEveryKthSplatLargerAndKeepsTheCoverage) {
  // A wall of small grey splats on a grid, looked at head-on: drawn whole, then every 4th.
  std::vector<splat::Gaussian> wall;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 100; ++x)
      wall.push_back(make_splat({-1.0f + 0.02f * x, -0.6f + 0.02f * y, 0}, {0.008f, 0.008f, 0.002f}, {0.6f, 0.6f, 0.6f}, 1));
  SceneLayers layers;
  layers.splats = wall;
  layers.background = {0, 0, 0, 1};
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  const Camera cam = test::test_camera({0, 0, 0}, 0, 0, 2.2f);
  Framebuffer target(cam.width, cam.height);
  auto draw = [&](int stride) {
    target.bind();
    r.draw(cam, {0, 0, cam.width, cam.height}, {true, true, stride});
    return target.read_rgba();
  };
  auto covered = [](const cv::Mat& rgba) {
    cv::Mat gray;
    cv::cvtColor(rgba, gray, cv::COLOR_RGBA2GRAY);
    return cv::countNonZero(gray > 60);
  };
  const cv::Mat whole = draw(1);
  EXPECT_EQ(r.splats_drawn(), wall.size());
  const cv::Mat lod = draw(4);
  EXPECT_EQ(r.splats_drawn(), wall.size() / 4);
  const int whole_px = covered(whole), lod_px = covered(lod);
  ASSERT_GT(whole_px, 2000);
  // Each drawn splat is twice as large, so the wall stays covered (measured: 94 % of the pixels); without the
  // enlargement a quarter of the splats would leave gaps.
  EXPECT_GT(lod_px, 0.9 * whole_px) << whole_px << " vs " << lod_px;
  EXPECT_LT(lod_px, 1.25 * whole_px) << whole_px << " vs " << lod_px;
  std::cout << "[ splat LOD ] covered pixels: whole " << whole_px << ", every 4th " << lod_px << "\n";
}

}  // namespace
}  // namespace lfg::render
