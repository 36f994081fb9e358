// `lfg4d segment` end to end on the teacher's fixture frames: the class map, overlay and logits files
// per image and per frame of a folder, the logits agreeing with the reference forward's, and the
// usage (exit 2) and failure (exit 1, naming the file) contracts.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "recon/bundled_model.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace fs = std::filesystem;
using lfg::test::lfg4d_binary;
using lfg::test::run_command;

namespace {

fs::path teacher_dir() { return lfg::test::shared_dir() / "teachers" / "espnetv2-cityscapes"; }
fs::path teacher() { return teacher_dir() / "espnetv2-s2.0-cityscapes.safetensors"; }
fs::path highway() { return teacher_dir() / "fixtures" / "highway_t4.png"; }

std::string segment(const std::string& args) {
  return lfg4d_binary().string() + " segment --threads 1 " + args + " 2>&1";
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

// The weights are committed under assets/: they must be found (not skipped), and be the teacher
// handed to the project byte for byte.
TEST(SegmentCli, TheBundledTeacherIsFoundAndIsTheSharedTeacher) {
  ASSERT_TRUE(fs::exists(lfg::bundled_teacher_path())) << lfg::bundled_teacher_path();
  EXPECT_TRUE(fs::exists(lfg::bundled_teacher_path().parent_path() / "NOTICE.md"));
  LFG_REQUIRE_FILE(teacher());
  EXPECT_TRUE(bytes(lfg::bundled_teacher_path()) == bytes(teacher()));
}

// The CamVid fixture frame at its own size (320x240, so nothing is resized): the logits file is the
// reference forward's within the parity tolerance, and the class map's share of each LFG class is
// the reference's class fractions (index.json) summed by the README's table.
TEST(SegmentCli, WritesTheReferenceLogitsAndTheirClassMapForAnImage) {
  LFG_REQUIRE_FILE(teacher());
  const fs::path fixtures = teacher_dir() / "fixtures", out = lfg::test::scratch_dir("segment-image");
  const fs::path frame = fixtures / "camvid_0016E5_07959.jpg";
  std::string output;
  ASSERT_EQ(run_command(segment("--teacher " + teacher().string() + " " + frame.string() + " --out " + out.string() +
                                " --size 320x240 --logits"),
                        &output),
            0)
      << output;
  std::ifstream index_file(fixtures / "index.json");
  const nlohmann::json index = nlohmann::json::parse(index_file);
  const nlohmann::json& fixture = index["cases"][2];
  ASSERT_EQ(fixture["frame"], frame.filename().string());

  const lfg::NpyArray ours = lfg::read_npy(out / "camvid_0016E5_07959.logits.npy");
  const lfg::NpyArray ref = lfg::read_npy(fixtures / "camvid_0016E5_07959_320x240_logits.npy");
  ASSERT_EQ(ours.shape, ref.shape);
  const auto a = ours.values<float>(), b = ref.values<float>();
  double max_error = 0;
  for (size_t i = 0; i < a.size(); ++i) max_error = std::max(max_error, std::abs(static_cast<double>(a[i]) - b[i]));
  EXPECT_LE(max_error, 1e-4 * fixture["max_abs_logit"].get<double>());

  const cv::Mat classes = cv::imread((out / "camvid_0016E5_07959.classes.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(classes.type(), CV_8U);
  ASSERT_EQ(classes.cols, 320);
  ASSERT_EQ(classes.rows, 240);
  // The README's table: the LFG class (road 0, vehicle 1, person 2, light 3, sign 4, sky 5,
  // background 6) of each Cityscapes trainId.
  const int lfg_of_train_id[20] = {0, 6, 6, 6, 6, 6, 3, 4, 6, 6, 5, 2, 2, 1, 1, 1, 1, 1, 1, 6};
  double expected[7] = {};
  for (int id = 0; id < 20; ++id) expected[lfg_of_train_id[id]] += fixture["class_fractions"][id].get<double>();
  for (int c = 0; c < 7; ++c) {
    const double share = cv::countNonZero(classes == c) / static_cast<double>(classes.total());
    EXPECT_NEAR(share, expected[c], 6e-4) << "LFG class " << c;  // index.json rounds to 4 decimals, 20 of them summed
  }
  const cv::Mat overlay = cv::imread((out / "camvid_0016E5_07959.overlay.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(overlay.size(), classes.size());
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

TEST(SegmentCli, AFolderOfFramesGetsOneSetPerFrameAndTheBundledTeacherByDefault) {
  LFG_REQUIRE_FILE(lfg::bundled_teacher_path());
  LFG_REQUIRE_FILE(highway());
  const fs::path dir = lfg::test::scratch_dir("segment-folder");
  fs::create_directories(dir / "drive");
  for (const char* name : {"a.png", "b.png"}) fs::copy_file(highway(), dir / "drive" / name);
  std::string output;
  ASSERT_EQ(run_command(segment((dir / "drive").string() + " --out " + (dir / "out").string() + " --size 128x64"), &output), 0)
      << output;
  for (const char* stem : {"000000", "000001"}) {
    const cv::Mat classes = cv::imread((dir / "out" / "drive" / (std::string(stem) + ".classes.png")).string(),
                                       cv::IMREAD_UNCHANGED);
    EXPECT_EQ(classes.size(), cv::Size(960, 540)) << stem << "\n" << output;  // the frame's size, not the network's
    EXPECT_TRUE(fs::exists(dir / "out" / "drive" / (std::string(stem) + ".overlay.png"))) << stem;
    EXPECT_FALSE(fs::exists(dir / "out" / "drive" / (std::string(stem) + ".logits.npy"))) << "only with --logits";
  }
}

TEST(SegmentCli, BadSizesAndMissingArgumentsAreUsageErrors) {
  const std::string out = (lfg::test::scratch_dir("segment-usage") / "out").string();
  std::string output;
  EXPECT_EQ(run_command(segment(highway().string() + " --out " + out + " --size 250x128"), &output), 2) << output;
  EXPECT_NE(output.find("multiple of 16"), std::string::npos) << output;
  EXPECT_EQ(run_command(segment(highway().string() + " --out " + out + " --size big"), &output), 2) << output;
  EXPECT_EQ(run_command(segment("--out " + out), &output), 2) << output;  // no input
  EXPECT_EQ(run_command(segment(highway().string()), &output), 2) << output;  // no --out
}

TEST(SegmentCli, FailuresExitOneNamingTheFile) {
  const fs::path dir = lfg::test::scratch_dir("segment-bad");
  const fs::path junk = dir / "junk.safetensors", missing = dir / "no-such.png";
  std::ofstream(junk) << "not weights";
  std::string output;
  EXPECT_EQ(run_command(segment("--teacher " + junk.string() + " " + highway().string() + " --out " + (dir / "o").string()),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find(junk.string() + ": "), std::string::npos) << output;
  LFG_REQUIRE_FILE(lfg::bundled_teacher_path());
  EXPECT_EQ(run_command(segment(missing.string() + " --out " + (dir / "o").string()), &output), 1) << output;
  EXPECT_NE(output.find(missing.string() + ": "), std::string::npos) << output;
}
