// The command line's contract: every verb is listed, bad usage exits 2, failures exit 1 with one
// line that names the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "tests/common/test_support.h"

using lfg::test::lfg4d_binary;
using lfg::test::run_command;

TEST(Cli, HelpListsEveryVerb) {
  std::string out;
  ASSERT_EQ(run_command(lfg4d_binary().string() + " --help", &out), 0) << out;
  for (const char* verb : {"synth", "predict", "fuse", "run", "batch", "render", "figure", "view", "eval", "validate", "train", "segment", "bench", "doctor"})
    EXPECT_NE(out.find(std::string("  ") + verb + " "), std::string::npos) << verb << "\n" << out;
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(run_command(lfg4d_binary().string() + " no-such-verb"), 2);
  EXPECT_EQ(run_command(lfg4d_binary().string()), 2);
  EXPECT_EQ(run_command(lfg4d_binary().string() + " eval --pred only.npz"), 2);  // --gt missing
}

TEST(Cli, FailureExitsOneWithTheFileNamed) {
  const auto dir = lfg::test::scratch_dir("cli_failure");
  std::ofstream(dir / "p.npz") << "not a zip archive";
  std::string out;
  const std::string junk = (dir / "p.npz").string();
  EXPECT_EQ(run_command(lfg4d_binary().string() + " eval --pred " + junk + " --gt " + junk, &out), 1);
  EXPECT_NE(out.find(junk), std::string::npos) << out;
  EXPECT_NE(out.find("lfg4d: error:"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
}
