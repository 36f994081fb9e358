// `lfg4d validate` end to end with the bundled model on two small held-out clips: the mean report has
// the observed / future / static-baseline columns with the right frame counts and goes to --out
// atomically; a file that is not a checkpoint fails with one line naming it.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/bundled_model.h"
#include "tests/common/test_support.h"

namespace fs = std::filesystem;

TEST(ValidateCli, MeansOverHeldOutClipsWithObservedFutureAndBaselineColumns) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path out = lfg::test::scratch_dir("validate") / "mean.json";
  std::string output;
  // Only stdout (the logs go to stderr): it must be the JSON alone, the same as the --out file.
  ASSERT_EQ(lfg::test::run_command("{ " + lfg::test::lfg4d_binary().string() +
                                       " validate --clips 2 --seed 2000000 --threads 1 --json --out " + out.string() +
                                       " 2>/dev/null; }",
                                   &output),
            0)
      << output;
  const nlohmann::json printed = nlohmann::json::parse(output, nullptr, false);
  ASSERT_FALSE(printed.is_discarded()) << "stdout is not JSON alone:\n" << output;
  EXPECT_EQ(printed["ground_truth"], "synthetic seeds 2000000..2000001");
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j, printed);
  EXPECT_EQ(j["reports"], 2);
  EXPECT_EQ(j["clips"]["observed"], 3);
  EXPECT_EQ(j["clips"]["future"], 3);
  const auto& c = j["columns"];
  EXPECT_EQ(c["observed"]["frames"].get<double>(), 6);  // 2 clips x 3 observed frames
  EXPECT_EQ(c["future"]["frames"].get<double>(), 6);
  EXPECT_EQ(c["static_baseline_future"]["frames"].get<double>(), 6);
  const double abs_rel = c["observed"]["depth"]["median_scale"]["abs_rel"].get<double>();
  EXPECT_GT(abs_rel, 0.0);  // a trained model, not the ground truth
  EXPECT_LT(abs_rel, 1.0);  // and not noise
  EXPECT_TRUE(c["future"]["segmentation"]["miou"].is_number());
  EXPECT_TRUE(c["future"]["motion"]["iou"].is_number());
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename(), "mean.json") << "left behind: " << e.path();
}

TEST(ValidateCli, ANonCheckpointIsAnErrorNamingTheFile) {
  const fs::path bad = lfg::test::scratch_dir("validate-bad") / "not-a-model.safetensors";
  std::ofstream(bad) << "this is not a safetensors file";
  std::string output;
  EXPECT_EQ(lfg::test::run_command(lfg::test::lfg4d_binary().string() + " validate --clips 1 --model " + bad.string(), &output),
            1);
  EXPECT_NE(output.find(bad.string()), std::string::npos) << output;
}

TEST(ValidateCli, ASizeTheBundledModelWasNotTrainedAtIsRefusedNamingIt) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  std::string output;
  EXPECT_EQ(lfg::test::run_command(lfg::test::lfg4d_binary().string() + " validate --clips 1 --threads 1 --size 518x294",
                                   &output),
            1);
  EXPECT_NE(output.find(lfg::bundled_model_path().string() + ": was trained at 224x126 only"), std::string::npos) << output;
  EXPECT_NE(output.find("--untrained-size"), std::string::npos) << output;
}

// CamVid's val split: every one of its 101 labelled frames scored once as an observed frame, each
// window's future frames against the later labels, six classes.
TEST(ValidateCli, ScoresSemanticsOnCamvidVal) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path camvid = lfg::test::shared_dir() / "data" / "camvid";
  LFG_REQUIRE_FILE(camvid);
  std::string output;
  ASSERT_EQ(lfg::test::run_command("{ " + lfg::test::lfg4d_binary().string() + " validate --clips 1 --threads 1 --json --camvid " +
                                       camvid.string() + " 2>/dev/null; }",
                                   &output),
            0)
      << output;
  const nlohmann::json j = nlohmann::json::parse(output, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << output;
  const auto& c = j["camvid"];
  EXPECT_EQ(c["frames"], 101);
  EXPECT_EQ(c["windows"], 34);                 // ceil(101 / 3)
  EXPECT_EQ(c["future_frames"], 32 * 3 + 2);  // windows from 0 to 93 have 3 later labels, 96 has 2, 98 none
  EXPECT_TRUE(c["observed"]["iou"]["traffic sign"].is_null());  // merged into light-or-sign
  const double miou = c["observed"]["miou"].get<double>();
  EXPECT_GT(miou, 0.30) << "CamVid val mIoU of the bundled model";
  EXPECT_LE(miou, 1.0);
}
