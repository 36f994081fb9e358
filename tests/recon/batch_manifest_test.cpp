// recon/batch/manifest.h: which clips a manifest names, their output folder names and ground truth.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include "recon/batch/manifest.h"
#include "tests/common/test_support.h"

using namespace lfg;
using namespace lfg::batch;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "x";
}

// A synth-style clip (folder with clip.mp4 + gt.npz), a KITTI-style one (image_l/ beside poses.txt), a
// bare video and a folder of frames.
fs::path make_clips(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  touch(dir / "synth" / "clip.mp4");
  touch(dir / "synth" / "gt.npz");
  touch(dir / "kitti" / "image_l" / "000000.png");
  touch(dir / "kitti" / "poses.txt");
  touch(dir / "bare.mp4");
  touch(dir / "frames" / "0001.jpg");
  touch(dir / "README.md");  // neither a video nor a folder: not a clip
  return dir;
}

}  // namespace

TEST(BatchManifest, FolderEntriesAreClipsInNameOrder) {
  const fs::path dir = make_clips("manifest_folder");
  const std::vector<ClipEntry> clips = read_manifest(dir);
  ASSERT_EQ(clips.size(), 4u);
  EXPECT_EQ(clips[0].name, "bare");
  EXPECT_EQ(clips[0].source, dir / "bare.mp4");
  EXPECT_TRUE(clips[0].ground_truth.empty());
  EXPECT_EQ(clips[1].name, "frames");
  EXPECT_EQ(clips[1].source, dir / "frames");
  EXPECT_EQ(clips[2].name, "kitti");
  EXPECT_EQ(clips[2].source, dir / "kitti" / "image_l");
  EXPECT_EQ(clips[2].ground_truth, dir / "kitti" / "poses.txt");
  EXPECT_EQ(clips[3].name, "synth");
  EXPECT_EQ(clips[3].source, dir / "synth" / "clip.mp4");
  EXPECT_EQ(clips[3].ground_truth, dir / "synth" / "gt.npz");
}

TEST(BatchManifest, TheBatchOutputAmongTheClipsIsNoClip) {
  const fs::path dir = make_clips("manifest_skip_out");
  fs::create_directories(dir / "out" / "bare");
  EXPECT_THROW(read_manifest(dir), Error);  // "out" holds neither frames nor a video
  const std::vector<ClipEntry> clips = read_manifest(dir, dir / "out");
  EXPECT_EQ(clips.size(), 4u);
}

TEST(BatchManifest, ListFileIsRelativeToItsFolderAndSkipsComments) {
  const fs::path dir = make_clips("manifest_list");
  std::ofstream(dir / "clips.txt") << "# my fleet\n\n  synth/clip.mp4  \nkitti/image_l\r\n" << (dir / "bare.mp4").string() << "\n";
  const std::vector<ClipEntry> clips = read_manifest(dir / "clips.txt");
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_EQ(clips[0].name, "synth_clip");
  EXPECT_EQ(clips[0].source, dir / "synth" / "clip.mp4");
  EXPECT_EQ(clips[1].name, "kitti_image_l");
  EXPECT_EQ(clips[1].ground_truth, dir / "kitti" / "poses.txt");
  EXPECT_EQ(clips[2].source, dir / "bare.mp4");
  EXPECT_EQ(clips[2].name.substr(clips[2].name.size() - 5), "_bare");
}

TEST(BatchManifest, BadEntriesAreNamedWithTheirLine) {
  const fs::path dir = make_clips("manifest_bad");
  const std::string list = (dir / "list.txt").string();
  auto message = [&](const std::string& text) {
    std::ofstream(list) << text;
    try {
      read_manifest(list);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("synth\nmissing.mp4\n").find(list + ":2: "), std::string::npos);
  EXPECT_NE(message("synth\nmissing.mp4\n").find("no such video file or folder"), std::string::npos);
  EXPECT_NE(message("synth\nsynth/clip.mp4\n").find("listed twice"), std::string::npos);
  fs::create_directories(dir / "x");  // another spelling of the same file
  EXPECT_NE(message("synth/clip.mp4\nx/../synth/clip.mp4\n").find("listed twice"), std::string::npos);
  EXPECT_NE(message("# nothing\n\n").find("lists no clips"), std::string::npos);
  touch(dir / "two" / "a.mp4");
  touch(dir / "two" / "b.mp4");
  EXPECT_NE(message("two\n").find("holds 2 videos"), std::string::npos);
}

// Issue 32: a FIFO blocked forever, /dev/zero and a 3 GB sparse file were read into memory whole.
TEST(BatchManifest, AFifoADeviceOrAHugeListIsRefusedUnread) {
  const fs::path dir = test::scratch_dir("manifest_unreadable");
  const fs::path fifo = dir / "fifo.txt";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  test::expect_file_error([&] { read_manifest(fifo); }, fifo.string());
  test::expect_file_error([] { read_manifest("/dev/zero"); }, "/dev/zero");
  const fs::path sparse = dir / "huge.txt";
  std::ofstream(sparse) << "";
  fs::resize_file(sparse, 3ull << 30);  // sparse: no disk used
  const std::string m = test::expect_file_error([&] { read_manifest(sparse); }, sparse.string());
  EXPECT_NE(m.find("larger than"), std::string::npos) << m;
}

// Issue 32: a NUL byte cut the line's path short (a different file ran); control bytes reached the terminal.
TEST(BatchManifest, ANulByteIsRefusedAndControlBytesAreEscaped) {
  const fs::path dir = make_clips("manifest_bytes");
  const fs::path list = dir / "list.txt";
  std::ofstream(list, std::ios::binary) << std::string("bare.mp4\0.extra\n", 16);
  std::string m = test::expect_file_error([&] { read_manifest(list); }, list.string() + ":1");
  EXPECT_NE(m.find("NUL byte"), std::string::npos) << m;
  std::ofstream(list, std::ios::binary) << "bare.mp4\nmissing\x1b[2J\x07.mp4\n";
  m = test::expect_file_error([&] { read_manifest(list); }, list.string() + ":2");
  EXPECT_EQ(m.find('\x1b'), std::string::npos) << m;
  EXPECT_EQ(m.find('\x07'), std::string::npos) << m;
  EXPECT_NE(m.find("missing?[2J?.mp4"), std::string::npos) << m;
}

// Issue 32: a rerun took an earlier batch's output folder (its figure.png) for a clip of frames.
TEST(BatchManifest, ABatchOutputIsNeverAClip) {
  const fs::path dir = make_clips("manifest_outputs");
  touch(dir / "old_out" / "batch_summary.json");  // an earlier --out inside the folder of clips
  touch(dir / "old_out" / "frames" / "figure.png");
  touch(dir / "old_out" / "frames" / "batch_clip.json");
  EXPECT_EQ(read_manifest(dir).size(), 4u);  // the four clips of make_clips, not old_out
  std::ofstream(dir / "list.txt") << "old_out\nbare.mp4\n";
  std::string m = test::expect_file_error([&] { read_manifest(dir / "list.txt"); }, (dir / "list.txt").string() + ":1");
  EXPECT_NE(m.find("output of an lfg4d batch"), std::string::npos) << m;
  std::ofstream(dir / "list.txt") << "old_out/frames\n";
  m = test::expect_file_error([&] { read_manifest(dir / "list.txt"); }, (dir / "list.txt").string() + ":1");
  EXPECT_NE(m.find("output of an lfg4d batch"), std::string::npos) << m;
}
