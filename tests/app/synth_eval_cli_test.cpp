// `lfg4d synth` and `lfg4d eval` end to end: outputs decode, ground truth scores perfectly against
// itself, bad input fails with one clear line and leaves no partial file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/clip.h"
#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"

using namespace lfg;
namespace fs = std::filesystem;

namespace {

std::string lfg4d() { return test::lfg4d_binary().string(); }

int run(const std::string& args, std::string* output = nullptr) { return test::run_command(lfg4d() + " " + args, output); }

size_t entries(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// The last line of the output (error messages are one line).
std::string last_line(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.substr(text.find_last_of('\n') + 1);
}

const fs::path& small_synth() {
  static const fs::path dir = [] {
    const fs::path d = test::scratch_dir("cli_synth") / "out";
    std::string output;
    EXPECT_EQ(run("synth --seed 4 --frames 6 --hz 10 --frame-size 98x56 --png --out " + d.string(), &output), 0) << output;
    return d;
  }();
  return dir;
}

}  // namespace

TEST(SynthEvalCli, SynthWritesADecodableVideoGroundTruthAndPngs) {
  const fs::path& dir = small_synth();
  const Clip clip = load_clip(dir / "clip.mp4");
  EXPECT_EQ(clip.size(), 6u);
  EXPECT_EQ(clip.width(), 98);
  EXPECT_EQ(clip.height(), 56);
  EXPECT_NEAR(clip.fps, 10.0, 1e-6);
  const Prediction gt = load_prediction(dir / "gt.npz");
  EXPECT_EQ(gt.kind, Prediction::Kind::GroundTruth);
  EXPECT_EQ(gt.frames.size(), 6u);
  const NpzArchive npz = read_npz(dir / "gt.npz");
  for (const char* name : {"depth", "local_points", "points", "conf", "motion", "segmentation", "instance", "images",
                           "camera_poses", "intrinsics", "frame_index", "time"})
    EXPECT_TRUE(npz.count(name)) << name;
  EXPECT_EQ(entries(dir / "frames"), 6u);
  EXPECT_TRUE(fs::exists(dir / "frames" / "000005.png"));
  EXPECT_EQ(entries(dir), 3u);  // clip.mp4, gt.npz, frames/: no temporary files left
}

TEST(SynthEvalCli, GroundTruthAgainstItselfIsPerfect) {
  const fs::path gt = small_synth() / "gt.npz";
  std::string output;
  ASSERT_EQ(run("eval --json --pred " + gt.string() + " --gt " + gt.string(), &output), 0) << output;
  const auto j = nlohmann::json::parse(output);
  const auto& all = j["columns"]["all"];
  EXPECT_EQ(all["frames"], 6);
  EXPECT_NEAR(all["depth"]["median_scale"]["abs_rel"].get<double>(), 0, 1e-6);
  EXPECT_NEAR(all["depth"]["scale_shift"]["rmse"].get<double>(), 0, 1e-3);
  EXPECT_NEAR(all["trajectory"]["ate"].get<double>(), 0, 1e-4);
  EXPECT_EQ(all["segmentation"]["pa"].get<double>(), 1.0);
  EXPECT_EQ(all["segmentation"]["miou"].get<double>(), 1.0);
  EXPECT_EQ(all["motion"]["iou"].get<double>(), 1.0);
  EXPECT_EQ(j["columns"]["future"]["frames"], 0);  // ground truth has no future frames
  ASSERT_EQ(run("eval --pred " + gt.string() + " --gt " + gt.string(), &output), 0) << output;
  EXPECT_NE(output.find("segmentation mIoU"), std::string::npos);
  EXPECT_NE(output.find("median scale"), std::string::npos);
}

TEST(SynthEvalCli, BadSynthInputFailsWithoutPartialFiles) {
  const fs::path root = test::scratch_dir("cli_synth_bad");
  std::string output;
  EXPECT_EQ(run("synth --frames 0 --frame-size 98x56 --out " + (root / "zero").string(), &output), 2);
  EXPECT_NE(output.find("--frames"), std::string::npos) << output;
  EXPECT_EQ(entries(root / "zero"), 0u);
  EXPECT_EQ(run("synth --frames 2 --frame-size 100x56 --out " + (root / "size").string(), &output), 2);
  EXPECT_NE(output.find("multiple of the patch size 14"), std::string::npos) << output;
  EXPECT_EQ(entries(root / "size"), 0u);
  // A folder that cannot be created: its parent is a regular file.
  const fs::path blocker = root / "file";
  { std::ofstream(blocker) << "x"; }
  EXPECT_EQ(run("synth --frames 2 --frame-size 98x56 --out " + (blocker / "out").string(), &output), 1);
  EXPECT_EQ(last_line(output).rfind("lfg4d: error: " + (blocker / "out").string() + ": ", 0), 0u) << output;
  EXPECT_EQ(entries(root), 1u);  // only the blocking file
}

TEST(SynthEvalCli, EvalNamesTheFileAndArrayOfBadInput) {
  const fs::path root = test::scratch_dir("cli_eval_bad");
  const fs::path gt = small_synth() / "gt.npz";
  // Missing camera_poses.
  NpzArchive npz = read_npz(gt);
  NpzWriter w;
  for (const auto& [name, array] : npz)
    if (name != "camera_poses") w.add(name, array);
  w.write(root / "no_poses.npz");
  std::string output;
  EXPECT_EQ(run("eval --pred " + (root / "no_poses.npz").string() + " --gt " + gt.string(), &output), 1);
  EXPECT_NE(last_line(output).find((root / "no_poses.npz").string()), std::string::npos) << output;
  EXPECT_NE(last_line(output).find("camera_poses"), std::string::npos) << output;
  // A prediction at another size than the ground truth.
  ASSERT_EQ(run("synth --seed 4 --frames 2 --frame-size 70x42 --out " + (root / "other").string(), &output), 0) << output;
  EXPECT_EQ(run("eval --pred " + (root / "other" / "gt.npz").string() + " --gt " + gt.string(), &output), 1);
  EXPECT_NE(last_line(output).find("70x42"), std::string::npos) << output;
  EXPECT_NE(last_line(output).find("98x56"), std::string::npos) << output;
  EXPECT_EQ(run("eval --pred " + (root / "absent.npz").string() + " --gt " + gt.string(), &output), 2);
}
