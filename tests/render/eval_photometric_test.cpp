// `lfg4d eval --scene DIR --photometric` end to end: a ground-truth scene fused with `--hold-out 3`
// agrees with the frames it holds out, its sky map drawing the sky its clouds leave out; the same
// frames fused as a pile (every camera at the first one's pose, the bundled model's old failure on
// real video) agree far less; and the mode refuses what it cannot score (skipped when the lfg4d binary
// has not been built).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"
#include "render/scene_frame_agreement.h"
#include "tests/common/test_support.h"

namespace lfg::render {
namespace {

// The JSON report of SCENE (stderr left out: a GL driver's warnings must not break the parse), with
// FLAGS added to the command.
nlohmann::json photometric_json(const std::filesystem::path& scene, const std::string& flags = "") {
  std::string output;
  const int rc = test::run_command(test::lfg4d_binary().string() + " eval --gl osmesa --photometric --json --scene " +
                                       scene.string() + " " + flags + " 2>/dev/null",
                                   &output);
  EXPECT_EQ(rc, 0) << output;
  return nlohmann::json::parse(output.substr(output.find('{')));
}

TEST(EvalPhotometric, AGroundTruthSceneAgreesWithItsHeldOutFramesAndAPileOfFramesDoesNot) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("eval_photometric");
  const auto truth_scene = test::fused_synthetic_scene(dir, 7, 12, "224x126", "--hold-out 3");
  std::string output;
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " fuse --no-export --pred " +
                                  (dir / "clip" / "gt.npz").string() + " --out " + (dir / "all").string(),
                              &output),
            0)
      << output;

  Prediction pile = load_prediction(dir / "clip" / "gt.npz");
  for (auto& f : pile.frames) {
    f.cam_to_world = pile.frames.front().cam_to_world;
    update_world_points(f);
  }
  save_prediction(pile, dir / "pile.npz");
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " fuse --no-export --hold-out 3 --pose-refine off --pred " +
                                  (dir / "pile.npz").string() + " --out " + (dir / "pile").string(),
                              &output),
            0)
      << output;

  // The same scene without its sky map: the sky a hole, scored at the frame's mean colour.
  Scene4D skyless = fusion::load_scene(truth_scene);
  ASSERT_FALSE(skyless.sky.empty());
  skyless.sky.release();
  fusion::save_scene(skyless, dir / "skyless");
  const nlohmann::json truth = photometric_json(truth_scene), piled = photometric_json(dir / "pile"),
                       every = photometric_json(dir / "all"), no_sky = photometric_json(dir / "skyless");
  auto figure = [](const nlohmann::json& j, const char* key) { return j["scene"][key].get<double>(); };
  std::printf("held-out frames: ground truth PSNR %.2f dB (covered pixels %.2f dB, SSIM %.3f, coverage %.3f); pile %.2f dB "
              "(%.2f dB, SSIM %.3f); previous frame %.2f dB; every frame of the scene fused from all %.2f dB (%.2f dB)\n",
              figure(truth, "mean_psnr"), figure(truth, "mean_psnr_covered"), figure(truth, "mean_ssim"),
              truth["mean_coverage"].get<double>(), figure(piled, "mean_psnr"), figure(piled, "mean_psnr_covered"),
              figure(piled, "mean_ssim"), truth["reference"]["mean_psnr"].get<double>(), figure(every, "mean_psnr"),
              figure(every, "mean_psnr_covered"));
  std::printf("without the sky map: %.2f dB (covered pixels %.2f dB, coverage %.3f)\n", figure(no_sky, "mean_psnr"),
              figure(no_sky, "mean_psnr_covered"), no_sky["mean_coverage"].get<double>());
  EXPECT_TRUE(truth["held_out"].get<bool>());
  EXPECT_EQ(truth["frames_scored"], 4);  // frames 2, 5, 8, 11
  EXPECT_EQ(truth["frames"][0]["frame_index"], 2);
  EXPECT_FALSE(every["held_out"].get<bool>());
  EXPECT_EQ(every["frames_scored"], 12);
  // The sky map fills the sky, about 9 % of the image, that fusion's clouds leave out. Measured: whole
  // image 23.30 dB with it, 19.47 dB without (the sky then scored at the frame's mean colour); coverage
  // 0.985 against 0.907; the pile 20.61 dB; covered pixels 23.8 dB against 20.7 dB.
  EXPECT_GT(truth["mean_coverage"].get<double>(), 0.97);
  EXPECT_LT(no_sky["mean_coverage"].get<double>(), truth["mean_coverage"].get<double>() - 0.05);
  EXPECT_GT(figure(truth, "mean_psnr"), figure(no_sky, "mean_psnr") + 2.5);
  EXPECT_GE(figure(truth, "mean_psnr_covered"), 21.0);
  EXPECT_LT(figure(piled, "mean_psnr_covered"), figure(truth, "mean_psnr_covered") - 2.0);
  EXPECT_LT(figure(piled, "mean_psnr"), figure(truth, "mean_psnr") - 0.5);
  EXPECT_LT(figure(piled, "mean_ssim"), figure(truth, "mean_ssim") - 0.03);

  // --figure: one row per worst frame (all four here), the frame itself in the first cell; the worst
  // frame read from the same run's report.
  const auto png = dir / "worst.png";
  const nlohmann::json drawn = photometric_json(truth_scene, "--figure " + png.string());
  cv::Mat bgr = cv::imread(png.string(), cv::IMREAD_COLOR), rgb;
  ASSERT_FALSE(bgr.empty());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  EXPECT_EQ(rgb.cols, 3 * 224);
  EXPECT_EQ(rgb.rows, 4 * (126 + kFigureCaptionHeight));
  const Scene4D scene = fusion::load_scene(truth_scene);
  const int worst = drawn["worst"][0];
  for (const auto& c : scene.cameras)
    if (c.frame_index == worst && !c.is_future)
      EXPECT_EQ(cv::norm(rgb(cv::Rect(0, kFigureCaptionHeight, 224, 126)), c.image, cv::NORM_INF), 0) << "frame " << worst;
}

TEST(EvalPhotometric, RefusesWhatItCannotScore) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("eval_photometric_refuses");
  Scene4D no_images;
  SceneCamera c;
  c.intrinsics = {80, 80, 79.5f, 47.5f};
  c.width = 160;
  c.height = 96;
  no_images.cameras.push_back(c);
  no_images.static_cloud.push_back({0, 0, 5}, {200, 0, 0}, 0, 1);
  fusion::save_scene(no_images, dir / "scene");
  const std::string eval = test::lfg4d_binary().string() + " eval --gl osmesa ";
  std::string output;
  EXPECT_EQ(test::run_command(eval + "--photometric --scene " + (dir / "scene").string(), &output), 1);
  const std::string prefix = "lfg4d: error: ";
  ASSERT_EQ(output.rfind(prefix, 0), 0u) << output;
  EXPECT_TRUE(test::clean_file_message(output.substr(prefix.size(), output.find('\n') - prefix.size()),
                                       (dir / "scene").string()))
      << output;
  EXPECT_NE(output.find("image"), std::string::npos) << output;
  EXPECT_NE(test::run_command(eval + "--scene " + (dir / "scene").string(), &output), 0);
  EXPECT_NE(output.find("--gt"), std::string::npos) << output;
  EXPECT_NE(test::run_command(eval + "--photometric --scene " + (dir / "scene").string() + " --gt " +
                                  (dir / "scene" / "scene.json").string(),
                              &output),
            0);
  EXPECT_NE(output.find("excludes"), std::string::npos) << output;
  EXPECT_EQ(test::run_command(eval + "--scene " + (dir / "scene").string() + " --figure " + (dir / "f.png").string(), &output), 2);
  EXPECT_NE(output.find("--photometric"), std::string::npos) << output;
  // Holding out every frame would leave nothing to draw: a usage error naming the flag, nothing written.
  EXPECT_EQ(test::run_command(test::lfg4d_binary().string() + " fuse --hold-out 1 --pred " +
                                  (dir / "scene" / "scene.npz").string() + " --out " + (dir / "held").string(),
                              &output),
            2);
  EXPECT_NE(output.find("--hold-out"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(dir / "held"));
}

}  // namespace
}  // namespace lfg::render
