// `lfg4d run`'s default output folder stays small: the prediction is stored once (the per-window cache
// is gone after a complete run), the splat sequence holds only the moving splats, the whole folder is
// at most 5x its static 3DGS PLY (the goal of issue 15; 3.97x measured on the 51-frame KITTI clip), and
// run prints each output's size and the total.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/disk_usage.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"

using namespace lfg;
namespace fs = std::filesystem;

TEST(RunOutputs, DefaultFolderIsAtMostFiveTimesTheStaticPly) {
  const fs::path dir = test::scratch_dir("run_outputs");
  SynthOptions o;
  o.seed = 7;
  o.frames = 6;
  o.width = 112;
  o.height = 56;
  const SynthClip clip = render_synthetic_clip(o);
  fs::create_directories(dir / "frames");
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    cv::Mat bgr;
    cv::cvtColor(clip.frames[f], bgr, cv::COLOR_RGB2BGR);
    cv::imwrite((dir / "frames" / ("00000" + std::to_string(f) + ".png")).string(), bgr);
  }
  std::string output;
  const fs::path out = dir / "out";
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " run " + (dir / "frames").string() + " --fps 10 --out " +
                                  out.string() + " --threads 1",
                              &output),
            0)
      << output;
  EXPECT_FALSE(fs::exists(out / "prediction.cache"));
  ASSERT_TRUE(fs::exists(out / "prediction.npz"));
  const uint64_t static_ply = fs::file_size(out / "splats_static.ply"), total = disk_bytes(out);
  EXPECT_LE(total, 5 * static_ply) << byte_text(total) << " vs " << byte_text(static_ply);
  ASSERT_TRUE(fs::exists(out / "splats_sequence")) << "the synthetic street has moving cars";
  for (const auto& frame : fs::directory_iterator(out / "splats_sequence"))  // same layout, far fewer splats
    EXPECT_LT(fs::file_size(frame.path()), static_ply / 4) << frame.path();
  EXPECT_NE(output.find("output sizes in " + out.string()), std::string::npos) << output;
  const size_t total_line = output.find("  total ");
  ASSERT_NE(total_line, std::string::npos) << output;
  EXPECT_NE(output.substr(total_line, output.find('\n', total_line) - total_line).find(byte_text(total)), std::string::npos)
      << output;
}

// A clip longer than --part-frames runs in parts (pipeline/clip_parts.h): a scene folder per part, the
// index, the whole clip's trajectory, and `eval --scene` on the parts folder scores the whole path.
TEST(RunOutputs, ALongClipRunsInPartsThatEvalScoresAsOneDrive) {
  const fs::path dir = test::scratch_dir("run_parts");
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " synth --frames 40 --frame-size 112x56 --out " + dir.string()), 0);
  std::string output;
  const fs::path out = dir / "out";
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " run " + (dir / "clip.mp4").string() + " --out " +
                                  out.string() + " --part-frames 16 --semantics model --no-export --threads 1",
                              &output),
            0)
      << output;
  EXPECT_NE(output.find("the clip ran in 3 parts of at most 16 frames"), std::string::npos) << output;
  for (const char* part : {"part-000", "part-001", "part-002"}) EXPECT_TRUE(fs::exists(out / part / "scene.json")) << part;
  EXPECT_FALSE(fs::exists(out / "scene.json"));
  EXPECT_TRUE(fs::exists(out / "figure.png"));
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " eval --scene " + out.string() + " --gt " +
                                  (dir / "gt.npz").string() + " --json",
                              &output),
            0)
      << output;
  const nlohmann::json report = nlohmann::json::parse(output.substr(output.find('{')));
  EXPECT_EQ(report["source_kind"], "parts");
  EXPECT_EQ(report["frames"], 40) << "every frame once, the ones two parts share too";
}
