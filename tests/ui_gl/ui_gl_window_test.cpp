// `lfg4d view --screenshot` end to end on a saved scene folder: offscreen under OSMesa with no display,
// and in a real GLFW window under Xvfb (skipped when xvfb-run is absent).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/fusion/scene_io.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "tests/ui_gl/synthetic_frames.h"

namespace lfg::test {
namespace {

std::filesystem::path saved_scene(const std::string& name) {
  const auto dir = scratch_dir(name) / "scene";
  fusion::save_scene(make_two_window_scene(), dir);
  return dir;
}

// The screenshot is the window's size and shows more than one flat colour (panels, text, the view).
void expect_window_picture(const std::filesystem::path& png, int width, int height) {
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  EXPECT_EQ(image.cols, width);
  EXPECT_EQ(image.rows, height);
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray, mean, stddev);
  EXPECT_GT(stddev[0], 10) << "a flat picture: " << png;
}

TEST(UiGlWindow, ScreenshotOffscreenWithoutADisplay) {
  const auto scene = saved_scene("ui_gl_offscreen");
  const auto png = scene.parent_path() / "shot.png";
  std::string out;
  const int rc = run_command("env -u DISPLAY -u WAYLAND_DISPLAY LFG_GL=osmesa " + lfg4d_binary().string() + " view " +
                                 scene.string() + " --screenshot " + png.string() + " --frames 4 --window-size 800x450",
                             &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("fps"), std::string::npos) << out;
  expect_window_picture(png, 800, 450);
}

TEST(UiGlWindow, RealWindowUnderXvfbStartsDrawsAndCloses) {
  if (run_command("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
  const auto scene = saved_scene("ui_gl_xvfb");
  const auto png = scene.parent_path() / "window.png";
  std::string out;
  const int rc = run_command("xvfb-run -a -s '-screen 0 1024x768x24' " + lfg4d_binary().string() + " view " +
                                 scene.string() + " --gl window --screenshot " + png.string() +
                                 " --frames 5 --window-size 800x450",
                             &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("5 frames"), std::string::npos) << out;
  expect_window_picture(png, 800, 450);
}

// A clip opened from the command line runs the bundled model; a second run takes every window from the
// per-clip cache under $XDG_CACHE_HOME.
TEST(UiGlWindow, AClipRunsTheModelOnceThenComesFromTheCache) {
  const auto model = std::filesystem::path(LFG_SOURCE_DIR) / "assets" / "lfg-small.safetensors";
  LFG_REQUIRE_FILE(model);
  const auto dir = scratch_dir("ui_gl_view_clip");
  const auto frames = synthetic_frames(dir, 5);  // windows at frames 0 and 2
  const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY LFG_GL=osmesa XDG_CACHE_HOME=" + (dir / "cache").string() +
                          " " + lfg4d_binary().string() + " view " + frames.string() + " --model " + model.string() +
                          " --screenshot " + (dir / "shot.png").string() + " --frames 2 --window-size 640x360";
  std::string out;
  ASSERT_EQ(run_command(cmd, &out), 0) << out;
  EXPECT_NE(out.find("view: 2 windows (0 from the cache at " + (dir / "cache" / "lfg4d" / "predict").string()),
            std::string::npos)
      << out;
  expect_window_picture(dir / "shot.png", 640, 360);
  ASSERT_EQ(run_command(cmd, &out), 0) << out;
  EXPECT_NE(out.find("view: 2 windows (2 from the cache"), std::string::npos) << out;
}

TEST(UiGlWindow, NoDisplayWithoutScreenshotIsAClearError) {
  std::string out;
  const int rc = run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + lfg4d_binary().string() + " view", &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("no display"), std::string::npos) << out;
}

// An idle window waits for input instead of drawing as fast as it can (issue 14, item 6). Measured
// under Xvfb with llvmpipe on the 2-core machine: 5.1 s of CPU in 3 s idle when it drew every frame
// (thousands a second), 0.04 s now. Bound: 0.3 s of CPU in 3 s (10 % of a core), after 3 s to load.
TEST(UiGlWindow, AnIdleWindowWaitsForInput) {
  if (run_command("command -v xvfb-run") != 0) GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
  const auto scene = saved_scene("ui_gl_idle");
  const auto script = scene.parent_path() / "idle.sh";
  // Its own settings folder: an interactive viewer reads (and on closing writes) the user's settings.
  std::ofstream(script) << "XDG_CONFIG_HOME=\"$3\" \"$1\" view \"$2\" --gl window --window-size 800x450 >/dev/null 2>&1 &\n"
                           "pid=$!\nsleep 3\na=$(cut -d' ' -f14,15 /proc/$pid/stat)\nsleep 3\n"
                           "b=$(cut -d' ' -f14,15 /proc/$pid/stat)\nkill $pid\necho \"cpu $a $b\"\n";
  std::string out;
  ASSERT_EQ(run_command("xvfb-run -a -s '-screen 0 1024x768x24' sh " + script.string() + " " + lfg4d_binary().string() +
                            " " + scene.string() + " " + (scene.parent_path() / "config").string(),
                        &out),
            0)
      << out;
  long u0 = 0, s0 = 0, u1 = 0, s1 = 0;
  ASSERT_EQ(std::sscanf(out.c_str() + out.find("cpu "), "cpu %ld %ld %ld %ld", &u0, &s0, &u1, &s1), 4) << out;
  const double cpu_seconds = static_cast<double>((u1 + s1) - (u0 + s0)) / sysconf(_SC_CLK_TCK);
  EXPECT_LT(cpu_seconds, 0.3) << "an idle viewer used " << cpu_seconds << " s of CPU in 3 s";
}

// `lfg4d view` takes `lfg4d fuse`'s fusion options (declared once, app/fusion_flags.h): a coarser
// voxel fuses a prediction into fewer points (measured on this clip: 29,864 at the default 0.005,
// 4,489 at 0.05).
TEST(UiGlWindow, FusionFlagsReachTheViewer) {
  const auto dir = scratch_dir("ui_gl_view_fusion");
  std::string out;
  ASSERT_EQ(run_command(lfg4d_binary().string() + " synth --seed 5 --frames 8 --frame-size 112x56 --out " + dir.string(), &out), 0)
      << out;
  auto points_drawn = [&](const std::string& flags) {
    std::string log;
    EXPECT_EQ(run_command("env -u DISPLAY -u WAYLAND_DISPLAY LFG_GL=osmesa " + lfg4d_binary().string() + " view " +
                              (dir / "gt.npz").string() + " --screenshot " + (dir / "v.png").string() +
                              " --frames 2 --window-size 800x450 " + flags,
                          &log),
              0)
        << log;
    const size_t at = log.find(" points,");
    EXPECT_NE(at, std::string::npos) << log;
    return at == std::string::npos ? 0L : std::stol(log.substr(log.rfind('(', at) + 1));
  };
  const long fine = points_drawn(""), coarse = points_drawn("--voxel-fraction 0.05");
  EXPECT_GT(fine, 4 * coarse) << fine << " points at the default voxel, " << coarse << " at 0.05";
  EXPECT_GT(coarse, 100);
}

}  // namespace
}  // namespace lfg::test
