// The pose refinement options are declared once (app/fusion_flags.h, PoseRefineFlags) and reach the
// refinement from the command line: what `predict` was given is what the prediction and, after `fuse`,
// fusion_report.json record.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recon/bundled_model.h"
#include "recon/file_read.h"
#include "tests/common/test_support.h"

namespace {
namespace fs = std::filesystem;
using lfg::test::lfg4d_binary;
using lfg::test::run_command;

TEST(PoseRefineFlagsCli, TheDepthPriorTiltAndHeadingPriorGivenToPredictAreTheOnesRefinementUsed) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path dir = lfg::test::scratch_dir("pose_refine_flags");
  const fs::path clip = lfg::test::synthetic_clip(dir, 6, 5);
  std::string text;
  const std::string lfg4d = lfg4d_binary().string() + " ";
  ASSERT_EQ(run_command(lfg4d + "predict --no-cache --threads 1 --pose-refine on --depth-prior 3 --depth-tilt 1.5 --heading-prior 5 --input " + clip.string() +
                            " --out " + (dir / "p.npz").string(),
                        &text),
            0)
      << text;
  ASSERT_EQ(run_command(lfg4d + "fuse --no-export --pred " + (dir / "p.npz").string() + " --out " + (dir / "scene").string(), &text), 0)
      << text;
  const auto report = nlohmann::json::parse(lfg::read_text_file(dir / "scene" / "fusion_report.json"));
  EXPECT_EQ(report["pose_refinement"]["mode"], "on");
  EXPECT_DOUBLE_EQ(report["pose_refinement"]["depth_prior_sigma"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(report["pose_refinement"]["depth_tilt_sigma"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(report["pose_refinement"]["heading_sigma_deg"].get<double>(), 5.0);
  EXPECT_GT(report["pose_refinement"]["applied"].get<int>(), 0);

  EXPECT_NE(run_command(lfg4d + "run " + clip.string() + " --depth-prior 0 --no-export --out " +
                            (dir / "run").string(),
                        &text),
            0);
  EXPECT_NE(text.find("--depth-prior"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "run"));
  EXPECT_NE(run_command(lfg4d + "run " + clip.string() + " --heading-prior 120 --no-export --out " + (dir / "run").string(), &text), 0);
  EXPECT_NE(text.find("--heading-prior"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

}  // namespace
