#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>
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

TEST(Clip, TicksOfA25FpsClipAt10HzAreTheNearestFrames) {
  // Tick k at k/10 s is frame 2.5 k: ties round away from zero, so steps alternate 3 and 2.
  EXPECT_EQ(sample_indices(26, 25, 10), (std::vector<int>{0, 3, 5, 8, 10, 13, 15, 18, 20, 23, 25}));
  EXPECT_EQ(tick_frame(7, 25, 10), 18);
  EXPECT_EQ(tick_frame(40, 25, 10), 100);  // 4 s
  EXPECT_EQ(tick_frame(7, 25, 0), 7);      // no sampling: every frame is a tick
  EXPECT_EQ(tick_frame(7, 25, 30), 7);     // asking for more than the source has
  // 29.97 fps at 10 Hz: ticks stay on the nearest frames however long the clip (no drift).
  EXPECT_EQ(tick_frame(1000, 30000.0 / 1001, 10), 2997);
}

// Frames 0..count-1 as PNGs, the blue channel of frame i = i (to tell them apart).
std::filesystem::path write_numbered_frames(const std::string& name, int count) {
  const auto dir = test::scratch_dir(name);
  for (int i = 0; i < count; ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "%03d.png", i);
    cv::imwrite((dir / file).string(), cv::Mat(kMinFrameSide, kMinFrameSide, CV_8UC3, cv::Scalar(i, 0, 0)));
  }
  return dir;
}

TEST(Clip, FolderFpsGivesTimesAndTheGridOfTheRate) {
  const auto dir = write_numbered_frames("clip_fps", 16);
  ClipOptions options;
  options.fps = 25;
  options.hz = 10;
  const Clip clip = load_clip(dir, options);
  EXPECT_EQ(clip.fps, 25);
  EXPECT_EQ(clip.hz, 10);
  EXPECT_EQ(clip.source_frames, 16);
  EXPECT_EQ(clip.frame_index, (std::vector<int>{0, 3, 5, 8, 10, 13, 15}));
  EXPECT_EQ(clip.tick, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  const std::vector<double> times{0, 0.12, 0.2, 0.32, 0.4, 0.52, 0.6};  // frame_index / 25
  ASSERT_EQ(clip.time.size(), times.size());
  for (size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(clip.time[i], times[i], 1e-12);
    EXPECT_EQ(clip.frames[i].at<cv::Vec3b>(0, 0)[2], clip.frame_index[i]);  // blue was written first (BGR)
  }
  EXPECT_EQ(clip.frame_of_tick(7), 18);  // past the end: what a future frame on tick 7 predicts
  EXPECT_NEAR(clip.time_of_frame(18), 0.72, 1e-12);

  ClipOptions every;  // every frame at the given rate
  every.fps = 25;
  const Clip all = load_clip(dir, every);
  ASSERT_EQ(all.size(), 16u);
  EXPECT_EQ(all.hz, 0);
  EXPECT_EQ(all.tick[9], 9);
  EXPECT_NEAR(all.time[9], 9 / 25.0, 1e-12);

  ClipOptions first;  // max_frames counts sampled frames
  first.fps = 25;
  first.hz = 10;
  first.max_frames = 3;
  EXPECT_EQ(load_clip(dir, first).frame_index, (std::vector<int>{0, 3, 5}));
}

TEST(Clip, ALaterPartKeepsTheClipsOwnTicksTimesAndFrames) {
  const auto dir = write_numbered_frames("clip_first_tick", 16);
  ClipOptions part;  // ticks 4, 5 of the 25 fps folder at 10 Hz: frames 10 and 13
  part.fps = 25;
  part.hz = 10;
  part.first_tick = 4;
  part.max_frames = 2;
  const Clip clip = load_clip(dir, part);
  EXPECT_EQ(clip.tick, (std::vector<int>{4, 5}));
  EXPECT_EQ(clip.frame_index, (std::vector<int>{10, 13}));
  EXPECT_NEAR(clip.time[0], 0.4, 1e-12);
  EXPECT_EQ(clip.frames[1].at<cv::Vec3b>(0, 0)[2], 13);
  part.first_tick = 7;  // frame 18: past the folder's 16
  const std::string message = test::expect_file_error([&] { load_clip(dir, part); }, dir.string());
  EXPECT_NE(message.find("ends before"), std::string::npos) << message;
}

TEST(Clip, FolderWithoutFpsAssumesTheDefault) {
  const auto dir = write_numbered_frames("clip_no_fps", 4);
  const Clip clip = load_clip(dir);  // logs a warning naming the folder and --fps
  EXPECT_EQ(clip.fps, kDefaultFolderFps);
  EXPECT_NEAR(clip.time[3], 3 / kDefaultFolderFps, 1e-12);
}

TEST(Clip, HandMadeClipFollowsItsGrid) {
  Clip clip;
  clip.fps = 25;
  clip.hz = 10;
  for (int k = 0; k < 3; ++k) clip.add(cv::Mat(2, 2, CV_8UC3), k);
  EXPECT_EQ(clip.frame_index, (std::vector<int>{0, 3, 5}));
  EXPECT_NEAR(clip.time[1], 0.12, 1e-12);
  EXPECT_NEAR(clip.sample_interval(), 0.1, 1e-12);
}

TEST(Clip, FolderOfFramesLoadsSortedAsRgbWithTimes) {
  const auto dir = test::scratch_dir("clip_folder");
  for (int i = 0; i < 5; ++i) {
    cv::Mat bgr(kMinFrameSide, 2 * kMinFrameSide, CV_8UC3, cv::Scalar(10 * i, 0, 200));  // B varies, R = 200
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), bgr);
  }
  ClipOptions options;
  options.fps = 10;
  options.hz = 5;
  const Clip clip = load_clip(dir, options);
  ASSERT_EQ(clip.size(), 3u);
  EXPECT_EQ(clip.frame_index, (std::vector<int>{0, 2, 4}));
  EXPECT_DOUBLE_EQ(clip.time[2], 0.4);
  EXPECT_EQ(clip.width(), 2 * kMinFrameSide);
  EXPECT_EQ(clip.frames[1].at<cv::Vec3b>(0, 0)[0], 200);  // red first
  EXPECT_EQ(clip.frames[1].at<cv::Vec3b>(0, 0)[2], 20);
}

// Issue 32: --fps 1e308 on a folder of frames and --hz 1e-300 on a video overflowed the tick's frame
// into an endless list of frame 0 (4.4 GB, then std::bad_alloc). Tick 1 is past every clip instead.
TEST(Clip, ExtremeRatesGiveOneTickInsteadOfEndlessOnes) {
  EXPECT_EQ(sample_indices(10, 1e308, 10), std::vector<int>{0});
  EXPECT_EQ(sample_indices(10, 25, 1e-300), std::vector<int>{0});
  EXPECT_EQ(tick_frame(2, 1e308, 10), std::numeric_limits<int>::max());
  EXPECT_EQ(tick_frame(1, 25, 1e-300), std::numeric_limits<int>::max());
}

// Issue 32: a folder of 1x1 PNGs was a clip ("done", 75 MB of scene) and training video.
TEST(Clip, FramesBelowTheMinimumSizeAreRefusedNamingTheFile) {
  const auto dir = test::scratch_dir("clip_tiny");
  for (int i = 0; i < 3; ++i)
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string m = test::expect_file_error([&] { load_clip(dir, ClipOptions{}); }, (dir / "f0.png").string());
  EXPECT_NE(m.find("is 1x1 pixels; a clip's frames must be at least 16x16"), std::string::npos) << m;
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
  EXPECT_EQ(clip.tick[1], 1);
  EXPECT_NEAR(clip.time[1], 13 / clip.fps, 1e-12);  // the frame's own time, not the tick's 0.5 s

  // A later part of the video decodes the frames the whole clip has there.
  ClipOptions later = options;
  later.first_tick = 15;
  const Clip part = load_clip(path, later);
  ASSERT_EQ(part.size(), 3u);
  EXPECT_EQ(part.frame_index, (std::vector<int>(clip.frame_index.begin() + 15, clip.frame_index.end())));
  cv::Mat diff;
  cv::absdiff(part.frames[0], clip.frames[15], diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
}
