#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "recon/clip.h"
#include "recon/error.h"
#include "tests/common/test_support.h"

using namespace lfg;

TEST(Clip, SamplingPicksNearestFrameToEachTick) {
  EXPECT_EQ(sample_indices(10, 25, 0), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(sample_indices(26, 25, 5), (std::vector<int>{0, 5, 10, 15, 20, 25}));
  EXPECT_EQ(sample_indices(11, 30, 4), (std::vector<int>{0, 8}));  // 7.5 rounds to 8; 15 is past the end
  EXPECT_EQ(sample_indices(3, 10, 50), (std::vector<int>{0, 1, 2}));  // asking for more than the source has
  EXPECT_TRUE(sample_indices(0, 25, 5).empty());
}

TEST(Clip, FolderOfFramesLoadsSortedAsRgbWithTimes) {
  const auto dir = test::scratch_dir("clip_folder");
  for (int i = 0; i < 5; ++i) {
    cv::Mat bgr(6, 8, CV_8UC3, cv::Scalar(10 * i, 0, 200));  // B varies, R = 200
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), bgr);
  }
  ClipOptions options;
  options.folder_fps = 10;
  options.hz = 5;
  const Clip clip = load_clip(dir, options);
  ASSERT_EQ(clip.size(), 3u);
  EXPECT_EQ(clip.frame_index, (std::vector<int>{0, 2, 4}));
  EXPECT_DOUBLE_EQ(clip.time[2], 0.4);
  EXPECT_EQ(clip.width(), 8);
  EXPECT_EQ(clip.frames[1].at<cv::Vec3b>(0, 0)[0], 200);  // red first
  EXPECT_EQ(clip.frames[1].at<cv::Vec3b>(0, 0)[2], 20);
}

TEST(Clip, MissingAndEmptyInputsNameThePath) {
  const auto dir = test::scratch_dir("clip_empty");
  try {
    load_clip(dir);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos);
  }
  EXPECT_THROW(load_clip(dir / "nope.mp4"), Error);
  std::ofstream(dir / "junk.mp4") << "not a video";
  EXPECT_THROW(load_clip(dir / "junk.mp4"), Error);
}

TEST(Clip, RealDashcamClipDecodesIgnoringAudio) {
  const auto path = test::shared_dir() / "clips/highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(path);
  ClipOptions options;
  options.hz = 2;
  const Clip clip = load_clip(path, options);
  EXPECT_NEAR(clip.fps, 25, 0.01);
  EXPECT_EQ(clip.width(), 960);
  EXPECT_EQ(clip.height(), 540);
  EXPECT_GE(clip.source_frames, 220);
  EXPECT_EQ(clip.size(), 18u);  // 0, 0.5, ..., 8.5 s of an 8.8 s clip
  EXPECT_EQ(clip.frame_index[1], 13);  // 12.5 rounds away from zero
}
