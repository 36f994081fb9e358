// Snapshots of known scenes under OSMesa compared with committed golden images (tolerance in
// render_test_support.h: max abs diff <= 2 on 99.9% of pixels). Goldens were generated once from
// renders inspected by eye; never regenerate them to make a test pass.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "render/scene_layers.h"
#include "tests/render/render_test_support.h"

namespace lfg::render {
namespace {

cv::Mat render(const SceneLayers& layers, const Camera& cam) {
  Renderer& r = test::test_renderer();
  r.set_layers(layers);
  return r.render_image(cam);
}

TEST(RenderSnapshot, FewSplats) {
  SceneLayers layers;
  const Eigen::Vector3f colors[] = {{0.9f, 0.2f, 0.2f}, {0.2f, 0.8f, 0.3f}, {0.2f, 0.4f, 0.95f}, {0.95f, 0.85f, 0.2f}};
  for (int i = 0; i < 4; ++i) {
    splat::Gaussian g;
    g.position = {-0.9f + 0.6f * i, 0.1f * i, 0.3f * (i % 2)};
    g.scale = {0.35f, 0.12f, 0.05f};
    g.rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f * i, Eigen::Vector3f::UnitZ()));
    g.color = colors[i];
    g.opacity = 0.8f;
    layers.splats.push_back(g);
  }
  test::expect_matches_golden(render(layers, test::test_camera({0, 0, 0}, 15, 20, 3.5f)), "few_splats");
}

TEST(RenderSnapshot, CubeOfColouredPoints) {
  SceneLayers layers;
  PointLayer cube;
  const int n = 9;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        cube.positions.push_back(Eigen::Vector3f(i, j, k) / (n - 1) - Eigen::Vector3f::Constant(0.5f));
        cube.colors.push_back({static_cast<uint8_t>(255 * i / (n - 1)), static_cast<uint8_t>(255 * j / (n - 1)),
                               static_cast<uint8_t>(255 * k / (n - 1))});
      }
  cube.point_size_px = 3;
  layers.points.push_back(cube);
  test::expect_matches_golden(render(layers, test::test_camera({0, 0, 0}, 35, 30, 2.6f)), "points_cube");
}

TEST(RenderSnapshot, FrustumWithImage) {
  SceneLayers layers;
  FrustumShape f;
  f.cam_to_world = look_at({0, 0, 0}, {0, 0, 1});
  f.width = 64;
  f.height = 40;
  f.intrinsics = {40, 40, 31.5f, 19.5f};
  f.depth = 1;
  add_frustum(layers.lines, f, kObservedColor);
  cv::Mat image(40, 64, CV_8UC3);  // quadrants: red, green / blue, white, so orientation is visible
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 64; ++x)
      image.at<cv::Vec3b>(y, x) = y < 20 ? (x < 32 ? cv::Vec3b(230, 40, 40) : cv::Vec3b(40, 200, 60))
                                         : (x < 32 ? cv::Vec3b(40, 60, 230) : cv::Vec3b(240, 240, 240));
  const auto k = f.corners();
  layers.images.push_back({{k[0], k[1], k[2], k[3]}, image, 1.0f});
  test::expect_matches_golden(render(layers, test::test_camera({0, 0, 0.6f}, -35, 20, 2.8f)), "frustum_image");
}

TEST(RenderSnapshot, TrajectoryObservedBlueFutureRedOverGrid) {
  Scene4D scene;
  auto camera_at = [](float z, float x, bool future, int frame, int window, int from) {
    SceneCamera c;
    c.cam_to_world = look_at({x, 0, z}, {x + 0.05f, 0, z + 1});
    c.intrinsics = {40, 40, 31.5f, 19.5f};
    c.width = 64;
    c.height = 40;
    c.time = frame * 0.5;
    c.frame_index = frame;
    c.is_future = future;
    c.window = window;
    c.predicted_from = from;
    return c;
  };
  for (int i = 0; i < 4; ++i) scene.cameras.push_back(camera_at(1.5f * i, 0.1f * i * i, false, i, 0, -1));
  for (int i = 4; i < 7; ++i) scene.cameras.push_back(camera_at(1.5f * i, 0.1f * i * i, true, i, 0, 3));
  // The viewer's rules (render/scene_layers.h): grid and frustum sizes from the scene's measured scale,
  // the frame at t (camera 3) larger and yellow. The golden "trajectory" of the earlier render-only
  // builder (1 m grid, 0.4 m frustums, the current frustum blue) was replaced by this one when render
  // and the viewer came to share one builder (issue 14); inspected by eye.
  const double t = 1.5;
  const SceneLayers layers = scene_layers(scene, nullptr, LayerOptions{},
                                          visible_at(scene, t, FramePreference::Observed, frame_period(scene)), t,
                                          measure_scene(scene));
  test::expect_matches_golden(render(layers, test::test_camera({0.5f, 0, 4.5f}, -70, 35, 9)), "trajectory_viewer_rules");
}

}  // namespace
}  // namespace lfg::render
