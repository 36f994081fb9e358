// The model options are declared once (app/model_flags.h) and mean the same in every command that
// runs the network: --model defaults to the bundled model everywhere, and a --size the checkpoint was
// not trained at is refused by each of them in the same words.
#include <gtest/gtest.h>

#include "recon/bundled_model.h"
#include "tests/common/test_support.h"

namespace {
namespace fs = std::filesystem;
using lfg::test::lfg4d_binary;
using lfg::test::run_command;

TEST(ModelFlagsCli, PredictRunsTheBundledModelWithoutModel) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path dir = lfg::test::scratch_dir("model_flags_bundled");
  const fs::path clip = lfg::test::synthetic_clip(dir, 6, 3);
  std::string text;
  ASSERT_EQ(run_command(lfg4d_binary().string() + " predict --no-cache --pose-refine off --threads 1 --input " +
                            clip.string() + " --out " + (dir / "p.npz").string(),
                        &text),
            0)
      << text;
  EXPECT_NE(text.find(lfg::bundled_model_path().string() + ": "), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "p.npz"));
}

TEST(ModelFlagsCli, EveryCommandRefusesASizeTheModelWasNotTrainedAt) {
  LFG_REQUIRE_FILE(lfg::bundled_model_path());
  const fs::path dir = lfg::test::scratch_dir("model_flags_size");
  const fs::path clip = lfg::test::synthetic_clip(dir, 6, 3);
  const std::string expected = lfg::bundled_model_path().string() + ": was trained at 224x126 only";
  for (const std::string& command :
       {"predict --no-cache --input " + clip.string() + " --out " + (dir / "p.npz").string(),
        "run " + clip.string() + " --no-export --out " + (dir / "run").string(), std::string("validate --clips 1")}) {
    SCOPED_TRACE(command);
    std::string text;
    EXPECT_EQ(run_command(lfg4d_binary().string() + " " + command + " --threads 1 --size 518x294", &text), 1) << text;
    EXPECT_NE(text.find(expected), std::string::npos) << text;
    EXPECT_NE(text.find("--untrained-size"), std::string::npos) << text;
  }
  EXPECT_FALSE(fs::exists(dir / "p.npz"));
  EXPECT_FALSE(fs::exists(dir / "run" / "prediction.npz"));
}

}  // namespace
