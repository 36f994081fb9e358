// `lfg4d render --video` end to end on a small scene: the frame count asked for, the size, the
// timeline burned in, and one-line refusals (skipped when the lfg4d binary has not been built).
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/videoio.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/video_writer.h"
#include "tests/common/test_support.h"

namespace lfg::render {
namespace {

// A grey road ahead of three observed cameras moving along +z, one second apart.
Scene4D drive_scene() {
  Scene4D s;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 200; ++j) s.static_cloud.push_back({-2 + 0.1f * i, 1.5f, -2 + 0.1f * j}, {120, 120, 120}, 0, 0.9f);
  for (int k = 0; k < 3; ++k) {
    SceneCamera c;
    c.frame_index = k;
    c.time = 1.0 * k;
    c.cam_to_world(2, 3) = 2.0f * k;
    c.intrinsics = {80, 80, 79.5f, 47.5f};
    c.width = 160;
    c.height = 96;
    s.cameras.push_back(c);
  }
  return s;
}

TEST(RenderVideo, SixtyFramesAskedForAreSixtyFramesOfTheSize) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("render_video");
  fusion::save_scene(drive_scene(), dir / "scene");
  const std::string base = test::lfg4d_binary().string() + " render --gl osmesa --scene " + (dir / "scene").string() +
                           " --image-size 160x96";
  std::string output;
  // 2 s of video at 30 fps: the clip's 2 s span played at its own speed.
  ASSERT_EQ(test::run_command(base + " --video " + (dir / "follow.mp4").string() + " --path follow --fps 30", &output), 0)
      << output;
  EXPECT_NE(output.find("60 frames at 30 fps"), std::string::npos) << output;
  EXPECT_EQ(count_video_frames(dir / "follow.mp4"), 60);
  cv::VideoCapture video((dir / "follow.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_WIDTH), 160);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_HEIGHT), 96);
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 30, 1e-6);
  // The timeline's bar, yellow up to t, lies along the bottom: the last frame's is yellow to the end.
  cv::Mat last, frame;
  while (video.read(frame)) last = frame.clone();
  ASSERT_FALSE(last.empty());
  const cv::Vec3b bar = last.at<cv::Vec3b>(last.rows - 4, last.cols - 8);  // BGR
  EXPECT_GT(bar[2], 150) << bar;
  EXPECT_GT(bar[1], 150) << bar;
  EXPECT_LT(bar[0], 150) << bar;

  // An orbit squeezed into 12 frames, and keyframes from a file.
  ASSERT_EQ(test::run_command(base + " --video " + (dir / "orbit.mp4").string() + " --path orbit:30,1.5x,1 --fps 6", &output), 0)
      << output;
  EXPECT_EQ(count_video_frames(dir / "orbit.mp4"), 12);
  std::ofstream(dir / "path.json") << R"({"keyframes": [{"time": 0, "eye": [0, -1, -3], "target": [0, 1.5, 4]},
                                                        {"time": 2, "eye": [1, -1, 1], "target": [0, 1.5, 8]}]})";
  ASSERT_EQ(test::run_command(base + " --video " + (dir / "keys.mp4").string() + " --path " + (dir / "path.json").string() +
                                  " --duration 1 --fps 10 --no-time",
                              &output),
            0)
      << output;
  EXPECT_EQ(count_video_frames(dir / "keys.mp4"), 10);
}

// A long clip's parts folder (pipeline/clip_parts.h) is one video: each part draws the frames in its own
// time. Part 0 (cameras 0, 1) has a grey road, part 1 (cameras 1, 2, from t = 1 s) a red one.
TEST(RenderVideo, ALongClipsPartsAreOneVideoEachPartDrawingItsOwnTime) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("render_video_parts");
  for (int k = 0; k < 2; ++k) {
    Scene4D part = drive_scene();
    part.cameras.erase(part.cameras.begin() + (k == 0 ? 2 : 0));
    if (k == 1)
      for (auto& c : part.static_cloud.color) c = {200, 30, 30};
    fusion::save_scene(part, dir / "clip" / ("part-00" + std::to_string(k)));
  }
  std::ofstream(dir / "clip" / "parts.json") << R"({"format": "lfg4d-parts", "version": 1, "part_frames": 2,
      "shared_frames": 1, "parts": [{"dir": "part-000", "first_tick": 0, "ticks": 2, "times": [0, 1], "frame_index": [0, 1]},
                                    {"dir": "part-001", "first_tick": 1, "ticks": 2, "times": [1, 2], "frame_index": [1, 2]}]})";
  std::string output;
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " render --gl osmesa --scene " + (dir / "clip").string() +
                                  " --image-size 160x96 --video " + (dir / "clip.mp4").string() + " --fps 10 --no-time",
                              &output),
            0)
      << output;
  EXPECT_NE(output.find("20 frames at 10 fps"), std::string::npos) << output;
  EXPECT_NE(output.find("2 parts"), std::string::npos) << output;
  ASSERT_EQ(count_video_frames(dir / "clip.mp4"), 20);
  // Frames 0..10 are before t = 1 s (u = i / 19 of 2 s: frame 10 is 1.05 s, part 1's), the rest after.
  cv::VideoCapture video((dir / "clip.mp4").string(), cv::CAP_FFMPEG);
  cv::Mat frame;
  for (int i = 0; video.read(frame); ++i) {
    const cv::Vec3b road = frame.at<cv::Vec3b>(frame.rows - 10, frame.cols / 2);  // BGR, the road below the camera
    if (i < 10) EXPECT_LT(std::abs(road[2] - road[1]), 30) << "frame " << i << " is part 0's grey road: " << road;
    else EXPECT_GT(road[2] - road[1], 80) << "frame " << i << " is part 1's red road: " << road;
  }
}

TEST(RenderVideo, RefusesBadPathsAndSizesInOneLine) {
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("render_video_bad");
  fusion::save_scene(drive_scene(), dir / "scene");
  const std::string base = test::lfg4d_binary().string() + " render --gl osmesa --scene " + (dir / "scene").string() +
                           " --video " + (dir / "v.mp4").string();
  for (const std::string& bad : {std::string(" --path follow:1,2,3,4"), std::string(" --path zoom"),
                                 std::string(" --image-size 161x96"), std::string(" --fps 0")}) {
    std::string output;
    EXPECT_NE(test::run_command(base + bad, &output), 0) << bad;
    EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << bad << ": " << output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "v.mp4"));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace lfg::render
