// `lfg4d render` and `lfg4d figure` end to end on a small synthetic scene folder (skipped when the
// lfg4d binary has not been built).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"

namespace lfg::render {
namespace {

// A 6 m wide road of red points ahead of two cameras looking along +z.
Scene4D road_scene() {
  Scene4D s;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 300; ++j)
      s.static_cloud.push_back({-3 + 0.1f * i, 1.5f, 2 + 0.1f * j}, {220, 30, 30}, 0, 0.9f);
  for (int k = 0; k < 2; ++k) {
    SceneCamera c;
    c.frame_index = k;
    c.time = 0.5 * k;
    c.cam_to_world(2, 3) = static_cast<float>(k);
    c.intrinsics = {80, 80, 79.5f, 47.5f};
    c.width = 160;
    c.height = 96;
    s.cameras.push_back(c);
  }
  return s;
}

TEST(RenderCommand, RendersAFrameCameraAndRejectsBadCameras) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("render_command");
  fusion::save_scene(road_scene(), dir / "scene");
  const std::string base = test::lfg4d_binary().string() + " render --gl osmesa --scene " + (dir / "scene").string();
  std::string output;
  ASSERT_EQ(test::run_command(base + " --camera frame:1 --image-size 160x96 --point-size 3 --out " + (dir / "f.png").string(),
                              &output),
            0)
      << output;
  const cv::Mat img = cv::imread((dir / "f.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 96);
  // The road fills the bottom of the view (red), the top stays background.
  const cv::Vec3b bottom = img.at<cv::Vec3b>(90, 80), top = img.at<cv::Vec3b>(5, 80);
  EXPECT_GT(bottom[2], 200) << "BGR " << bottom;
  EXPECT_LT(top[2], 60) << "BGR " << top;
  EXPECT_EQ(test::run_command(base + " --camera orbit:30,40,12 --image-size 160x96 --out " + (dir / "o.png").string(), &output), 0)
      << output;
  EXPECT_EQ(test::run_command(base + " --camera frame:7 --out " + (dir / "x.png").string(), &output), 1);
  EXPECT_NE(output.find("frame 7"), std::string::npos) << output;
  EXPECT_EQ(test::run_command(base + " --camera orbit:1,2 --out " + (dir / "x.png").string(), &output), 1);
  EXPECT_NE(output.find("orbit:AZ,EL,DIST"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

// Through a frame's camera, `render`'s defaults give a full image of a ground-truth scene (issue 14's
// goal: at least 20 dB PSNR on the lower half, the street): --draw auto draws splats there. Points leave
// black gaps between them; the issue measured 13.7 dB for them and 23.9 dB for splats.
TEST(RenderCommand, ThroughAFrameCameraTheDefaultsGiveAFullImage) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("render_frame_psnr");
  const std::string bin = test::lfg4d_binary().string();
  std::string output;
  ASSERT_TRUE(std::filesystem::exists(test::fused_synthetic_scene(dir, 7, 8, "224x126") / "scene.json"));
  const Scene4D scene = fusion::load_scene(dir / "scene");
  const SceneCamera* frame = nullptr;
  for (const auto& c : scene.cameras)
    if (c.frame_index == 6 && !c.is_future) frame = &c;
  ASSERT_TRUE(frame && !frame->image.empty()) << "the scene keeps frame 6's image";
  // PSNR against the frame, over the rows FROM..TO of frame 6's picture drawn with FLAGS.
  auto rows_psnr = [&](const std::string& flags, int from, int to) {
    const auto png = dir / "f.png";
    EXPECT_EQ(test::run_command(bin + " render --gl osmesa --scene " + (dir / "scene").string() +
                                    " --camera frame:6 --image-size 224x126 " + flags + " --out " + png.string(),
                                &output),
              0)
        << output;
    cv::Mat bgr = cv::imread(png.string(), cv::IMREAD_COLOR), rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const cv::Rect rows(0, from, rgb.cols, to - from);
    return cv::PSNR(rgb(rows), frame->image(rows));
  };
  const double defaults = rows_psnr("", 63, 126), points = rows_psnr("--draw points", 63, 126);  // the lower half
  std::printf("through frame 6: %.1f dB with the defaults, %.1f dB with points\n", defaults, points);
  EXPECT_GE(defaults, 20.0);
  EXPECT_GT(defaults, points + 3) << "the default must be the full image, not the points' gaps";

  // The top rows are the street's sky: the scene's sky map draws it, --no-sky leaves the background.
  ASSERT_FALSE(scene.sky.empty());
  auto top_psnr = [&](const std::string& flags) { return rows_psnr(flags, 0, 12); };
  const double sky = top_psnr(""), no_sky = top_psnr("--no-sky");
  std::printf("frame 6's top rows: %.1f dB with the sky map, %.1f dB without\n", sky, no_sky);
  EXPECT_GT(sky, no_sky + 6);
}

}  // namespace
}  // namespace lfg::render
