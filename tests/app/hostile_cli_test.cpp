// The command line against hostile arguments (issue 17): an output that is an input is refused
// before anything is written, and device files get one line instead of a read that never ends.
#include <gtest/gtest.h>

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

}  // namespace
