// The CamVid reader: the class table, the runs of consecutive labelled frames, and refusal of
// label images it cannot trust. Hand-made files in a scratch folder, plus the real dataset's counts.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "recon/datasets/camvid.h"
#include "recon/semantics.h"
#include "tests/common/test_support.h"

namespace lfg::camvid {
namespace {

namespace fs = std::filesystem;

uint8_t only(SemanticClass c) { return static_cast<uint8_t>(1u << static_cast<int>(c)); }

TEST(Camvid, MapsTheElevenClassesAsTheTableSays) {
  EXPECT_EQ(allowed_classes(0), only(SemanticClass::Sky));
  EXPECT_EQ(allowed_classes(3), only(SemanticClass::Road));
  EXPECT_EQ(allowed_classes(8), only(SemanticClass::Vehicle));
  EXPECT_EQ(allowed_classes(9), only(SemanticClass::Person));
  EXPECT_EQ(allowed_classes(10), only(SemanticClass::Person));
  for (int background : {1, 2, 4, 5, 7}) EXPECT_EQ(allowed_classes(background), only(SemanticClass::Background));
  EXPECT_EQ(allowed_classes(6), only(SemanticClass::TrafficLight) | only(SemanticClass::TrafficSign));
  EXPECT_EQ(allowed_classes(11), 0);
}

void write_frame(const fs::path& root, const std::string& split, const std::string& stem, const cv::Mat& label) {
  fs::create_directories(root / split / "images");
  fs::create_directories(root / split / "labels");
  cv::imwrite((root / split / "images" / (stem + ".png")).string(), cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(10, 20, 30)));
  cv::imwrite((root / split / "labels" / (stem + ".png")).string(), label);
}

TEST(Camvid, ReadsLabelsAsAllowedClassMasks) {
  const fs::path root = test::scratch_dir("camvid-labels");
  cv::Mat ids(kHeight, kWidth, CV_8U, cv::Scalar(3));
  ids.at<uint8_t>(0, 0) = 6;
  ids.at<uint8_t>(10, 20) = 11;
  ids.at<uint8_t>(239, 319) = 8;
  write_frame(root, "train", "0001TP_000030", ids);
  const cv::Mat allowed = read_allowed(root / "train" / "labels" / "0001TP_000030.png");
  EXPECT_EQ(allowed.at<uint8_t>(5, 5), only(SemanticClass::Road));
  EXPECT_EQ(allowed.at<uint8_t>(0, 0), only(SemanticClass::TrafficLight) | only(SemanticClass::TrafficSign));
  EXPECT_EQ(allowed.at<uint8_t>(10, 20), 0);
  EXPECT_EQ(allowed.at<uint8_t>(239, 319), only(SemanticClass::Vehicle));
}

TEST(Camvid, RefusesALabelOfTheWrongSizeOrAnUnknownClass) {
  const fs::path root = test::scratch_dir("camvid-bad");
  write_frame(root, "train", "0001TP_000030", cv::Mat(100, 100, CV_8U, cv::Scalar(3)));
  const fs::path small = root / "train" / "labels" / "0001TP_000030.png";
  EXPECT_NE(test::expect_file_error([&] { read_allowed(small); }, small.string()).find("320x240"), std::string::npos);
  cv::Mat ids(kHeight, kWidth, CV_8U, cv::Scalar(3));
  ids.at<uint8_t>(1, 1) = 12;
  write_frame(root, "train", "0001TP_000060", ids);
  const fs::path unknown = root / "train" / "labels" / "0001TP_000060.png";
  EXPECT_NE(test::expect_file_error([&] { read_allowed(unknown); }, unknown.string()).find("12"), std::string::npos);
  fs::remove(root / "train" / "labels" / "0001TP_000060.png");
  test::expect_file_error([&] { load_split(root, "train"); }, (root / "train" / "images" / "0001TP_000060.png").string());
}

TEST(Camvid, SplitsSequencesIntoRunsOfOneStep) {
  const fs::path root = test::scratch_dir("camvid-runs");
  const cv::Mat road(kHeight, kWidth, CV_8U, cv::Scalar(3));
  for (const char* stem : {"0001TP_000090", "0001TP_000030", "0001TP_000060", "0001TP_000150", "0006R0_f00930",
                           "0006R0_f00932", "0006R0_f00934"})
    write_frame(root, "train", stem, road);
  const std::vector<camvid::Run> runs = load_split(root, "train");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].frames.size(), 3u);  // 30, 60, 90 (sorted by number)
  EXPECT_EQ(runs[0].frames[0].number, 30);
  EXPECT_EQ(runs[0].step, 30);
  EXPECT_DOUBLE_EQ(runs[0].hz(), 1.0);
  EXPECT_EQ(runs[1].frames.size(), 1u);  // 150 after a gap
  EXPECT_EQ(runs[2].frames.size(), 3u);
  EXPECT_EQ(runs[2].frames[0].sequence, "0006R0");
  EXPECT_DOUBLE_EQ(runs[2].hz(), 15.0);
}

TEST(Camvid, TheSharedDatasetHasItsDocumentedSplits) {
  const fs::path root = test::shared_dir() / "data" / "camvid";
  LFG_REQUIRE_FILE(root);
  auto count = [](const std::vector<camvid::Run>& runs) {
    size_t n = 0;
    for (const camvid::Run& r : runs) n += r.frames.size();
    return n;
  };
  EXPECT_EQ(count(load_split(root, "train")), 367u);
  const std::vector<camvid::Run> val = load_split(root, "val");
  EXPECT_EQ(count(val), 101u);
  ASSERT_EQ(val.size(), 1u);  // 0016E5 frames 7959..8159, every second video frame
  EXPECT_EQ(val[0].step, 2);
}

}  // namespace
}  // namespace lfg::camvid
