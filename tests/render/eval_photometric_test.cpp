// `lfg4d eval --scene DIR --photometric` end to end: a ground-truth scene fused with `--hold-out 3`
// agrees with the frames it holds out; the same frames fused as a pile (every camera at the first one's
// pose, the bundled model's old failure on real video) agree far less; and the mode refuses what it
// cannot score (skipped when the lfg4d binary has not been built).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"

namespace lfg::render {
namespace {

nlohmann::json photometric_json(const std::filesystem::path& scene) {
  std::string output;
  const int rc = test::run_command(test::lfg4d_binary().string() + " eval --gl osmesa --photometric --json --scene " +
                                       scene.string(),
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

  const nlohmann::json truth = photometric_json(truth_scene), piled = photometric_json(dir / "pile"),
                       every = photometric_json(dir / "all");
  const double truth_psnr = truth["scene"]["mean_psnr"], pile_psnr = piled["scene"]["mean_psnr"],
               every_psnr = every["scene"]["mean_psnr"];  // own points in: a consistency score
  std::printf("held-out frames' mean PSNR: ground truth %.2f dB (SSIM %.3f, coverage %.3f), pile %.2f dB (SSIM %.3f); "
              "previous frame %.2f dB; every frame of the scene fused from all %.2f dB\n",
              truth_psnr, truth["scene"]["mean_ssim"].get<double>(), truth["mean_coverage"].get<double>(), pile_psnr,
              piled["scene"]["mean_ssim"].get<double>(), truth["reference"]["mean_psnr"].get<double>(), every_psnr);
  EXPECT_TRUE(truth["held_out"].get<bool>());
  EXPECT_EQ(truth["frames_scored"], 4);  // frames 2, 5, 8, 11
  EXPECT_EQ(truth["frames"][0]["frame_index"], 2);
  EXPECT_FALSE(every["held_out"].get<bool>());
  EXPECT_EQ(every["frames_scored"], 12);
  EXPECT_GE(truth_psnr, 18.0);
  EXPECT_GT(truth["mean_coverage"].get<double>(), 0.5);
  // Measured: 23.3 dB against 20.4 dB; the previous frame gives 22.7 dB. With the true geometry the
  // scene draws an unseen frame better than showing the last frame does; the pile does not.
  EXPECT_LT(pile_psnr, truth_psnr - 2.0);
  EXPECT_LT(piled["scene"]["mean_ssim"].get<double>(), truth["scene"]["mean_ssim"].get<double>());
  const double reference = truth["reference"]["mean_psnr"];
  EXPECT_GT(truth_psnr, reference);
  EXPECT_LT(pile_psnr, reference);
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
}

}  // namespace
}  // namespace lfg::render
