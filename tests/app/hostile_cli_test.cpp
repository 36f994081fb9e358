// The command line against hostile arguments (issue 17): an output that is an input is refused
// before anything is written, and device files get one line instead of a read that never ends.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <fstream>

#include "tests/common/test_support.h"

using lfg::test::lfg4d_binary;
using lfg::test::run_command;

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs the command; expects exit 1 and a single "lfg4d: error:" line that names `path`.
void expect_one_line_error(const std::string& args, const std::string& path) {
  std::string out;
  EXPECT_EQ(run_command(lfg4d_binary().string() + " " + args, &out), 1) << out;
  EXPECT_NE(out.find("lfg4d: error: " + path), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
}

TEST(HostileCli, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const auto dir = lfg::test::scratch_dir("cli_out_is_input");
  const std::string pred = (dir / "p.npz").string(), clip = (dir / "clip.mp4").string();
  std::ofstream(pred) << "the user's prediction";
  std::ofstream(clip) << "the user's video";
  expect_one_line_error("figure --pred " + pred + " --out " + pred, pred);
  expect_one_line_error("figure --pred " + pred + " --out " + (dir / "." / "p.npz").string(),
                        (dir / "." / "p.npz").string());
  const std::string model = (dir / "m.safetensors").string();
  std::ofstream(model) << "weights";
  expect_one_line_error("predict --model " + model + " --input " + clip + " --out " + clip, clip);
  expect_one_line_error("predict --model " + model + " --input " + clip + " --out " + model, model);
  EXPECT_EQ(read_all(pred), "the user's prediction");
  EXPECT_EQ(read_all(clip), "the user's video");
  EXPECT_EQ(read_all(model), "weights");
}

TEST(HostileCli, DevicesAsInputsGiveOneLine) {
  // `--pred /dev/zero` read forever.
  const auto dir = lfg::test::scratch_dir("cli_devices");
  expect_one_line_error("fuse --pred /dev/zero --out " + (dir / "scene").string(), "/dev/zero");
  expect_one_line_error("figure --pred /dev/zero --out " + (dir / "f.png").string(), "/dev/zero");
}

// Issue 32: a FIFO as manifest blocked forever, /dev/zero took 4.4 GB before std::bad_alloc.
TEST(HostileCli, ABatchManifestThatIsADeviceOrAFifoGetsOneLine) {
  const auto dir = lfg::test::scratch_dir("cli_batch_devices");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& manifest : {std::string("/dev/zero"), fifo}) {
    expect_one_line_error("batch " + manifest + " --out " + (dir / "out").string(), manifest);
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  }
}

// Runs the command; expects the usage status 2 and one "lfg4d: error:" line that holds `words`.
void expect_usage_line(const std::string& args, const std::string& words) {
  std::string out;
  EXPECT_EQ(run_command(lfg4d_binary().string() + " " + args, &out), 2) << out;
  EXPECT_EQ(out.rfind("lfg4d: error: ", 0), 0u) << out;
  EXPECT_NE(out.find(words), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
  EXPECT_EQ(out.find("17976931348623157"), std::string::npos) << "DBL_MAX in 309 digits: " << out;
}

// Issue 32: --fps nan was taken as unset (with a misleading warning), --hz nan as "every frame"; a
// number out of range printed DBL_MAX in 309 digits; --shard "" and Slurm's count without its ID ran
// the whole manifest, and the shard errors exited 1.
TEST(HostileCli, NanRatesRangesAndShardMistakesAreOneUsageLine) {
  const auto dir = lfg::test::scratch_dir("cli_usage");
  const std::string clip = (dir / "clip.mp4").string(), out = " --out " + (dir / "out").string();
  std::ofstream(clip) << "never read";
  expect_usage_line("run " + clip + " --fps nan" + out, "--fps: 'nan' is not a number above 0");
  expect_usage_line("run " + clip + " --hz nan" + out, "--hz: 'nan' is not a number of 0 or more");
  expect_usage_line("run " + clip + " --hz inf" + out, "--hz: 'inf' is not a number of 0 or more");
  expect_usage_line("run " + clip + " --fps 0" + out, "--fps: '0' is not a number above 0");
  expect_usage_line("batch " + clip + " --jobs 0" + out, "--jobs: '0' is not a number above 0");
  expect_usage_line("batch " + clip + " --shard ''" + out, "--shard '' is not I/N");
  expect_usage_line("batch " + clip + " --shard 3/2" + out, "not below the number of shards");
  for (const std::string& env : {"SLURM_ARRAY_TASK_COUNT=4", "SLURM_ARRAY_TASK_ID=1"}) {
    std::string output;
    EXPECT_EQ(run_command("env " + env + " " + lfg4d_binary().string() + " batch " + clip + out, &output), 2) << output;
    EXPECT_NE(output.find("is set but SLURM_ARRAY_TASK_"), std::string::npos) << output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
