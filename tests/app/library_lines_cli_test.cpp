// Issue 32 (raw library text): what FFmpeg, libpng and glog (c10d's socket errors; Ceres's
// "Terminating" lines) print on their own must not reach the terminal. Each run here once showed
// such a line beside lfg4d's own; now it is lfg4d's one line and nothing else. With --verbose the
// libraries speak again, which shows each run here does reach the library it tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "tests/common/test_support.h"

namespace fs = std::filesystem;
using lfg::test::lfg4d_binary;
using lfg::test::run_command;

namespace {

// Exit 1, no library's line, and the last line lfg4d's error holding `words` (`run` logs what it
// loads before).
void expect_only_our_line(const std::string& args, const std::string& words) {
  std::string out;
  EXPECT_EQ(run_command(lfg4d_binary().string() + " " + args, &out), 1) << out;
  EXPECT_TRUE(lfg::test::no_library_lines(out));
  const size_t last = out.rfind('\n', out.size() - 2) + 1;  // npos + 1 == 0: a single line
  EXPECT_EQ(out.compare(last, 14, "lfg4d: error: "), 0) << out;
  EXPECT_NE(out.find(words, last), std::string::npos) << out;
}

// The same with --verbose: the library's own line is there again.
void expect_library_line_when_verbose(const std::string& args) {
  std::string out;
  run_command(lfg4d_binary().string() + " --verbose " + args, &out);
  EXPECT_FALSE(lfg::test::no_library_lines(out)) << "--verbose shows no library line, so the test reaches none:\n" << out;
}

int free_port() {
  return 29600 + static_cast<int>(::getpid() % 1000);  // nobody listens: rank 0 is never started
}

TEST(LibraryLinesCli, ABrokenVideoACorruptPngAndAFailedRendezvousGetOnlyLfg4dsLine) {
  const fs::path dir = lfg::test::scratch_dir("library_lines");
  // An MP4 with a file type box and no movie box: FFmpeg says "moov atom not found".
  const fs::path video = dir / "truncated.mp4";
  std::ofstream(video, std::ios::binary) << std::string("\0\0\0\x18" "ftypmp42\0\0\0\0mp42isom", 24) << std::string(4096, 'x');
  const std::string run_video = "run " + video.string() + " --out " + (dir / "v").string();
  expect_only_our_line(run_video, video.string() + ": cannot open as a video");
  expect_library_line_when_verbose(run_video);

  // A folder of frames whose second PNG is cut short: libpng says "libpng error: Read Error".
  const fs::path frames = dir / "frames";
  fs::create_directories(frames);
  cv::imwrite((frames / "0000.png").string(), cv::Mat(32, 32, CV_8UC3, cv::Scalar(10, 20, 30)));
  std::ifstream in(frames / "0000.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(frames / "0001.png", std::ios::binary) << png.substr(0, png.size() / 2);
  const std::string run_frames = "run " + frames.string() + " --fps 10 --out " + (dir / "f").string();
  expect_only_our_line(run_frames, (frames / "0001.png").string() + ": frame 1 cannot be decoded");
  expect_library_line_when_verbose(run_frames);

  // Rank 1 of 2 with no rank 0: c10d logs each failed connect through glog.
  const fs::path config = dir / "config.json";
  std::ofstream(config) << R"({"model": {"enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2, "enc_img_size": 56,
    "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2, "head_dec_embed_dim": 32, "head_dec_depth": 1,
    "head_dec_num_heads": 2, "point_dec_out_dim": 32, "camera_dec_out_dim": 16}, "input_width": 56,
    "input_height": 42, "observed": 2, "future": 0, "batch": 2, "threads": 1})";
  const std::string train = "train --config " + config.string() + " --out " + (dir / "w.safetensors").string();
  const std::string env = "env RANK=1 WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(free_port()) +
                          " LFG_DIST_TIMEOUT_S=3 ";
  std::string out;
  EXPECT_EQ(run_command(env + lfg4d_binary().string() + " " + train, &out), 1) << out;
  EXPECT_TRUE(lfg::test::no_library_lines(out));
  EXPECT_NE(out.find("cannot join the group at 127.0.0.1:"), std::string::npos) << out;
  run_command(env + lfg4d_binary().string() + " --verbose " + train, &out);
  EXPECT_FALSE(lfg::test::no_library_lines(out)) << "c10d logged nothing through glog:\n" << out;
}

}  // namespace
