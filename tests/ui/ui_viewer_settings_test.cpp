// What the viewer remembers between runs: layer options, camera mode, recent files and moved panels
// round-trip through the settings file; a bad file gives the defaults instead of an error; the recent list keeps
// the latest first, without duplicates, at most kRecentFiles.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/common/test_support.h"
#include "ui/viewer_settings.h"

namespace lfg::ui {
namespace {

namespace fs = std::filesystem;

TEST(UiViewerSettings, RoundTripThroughTheFile) {
  const fs::path file = test::scratch_dir("viewer_settings") / "cfg" / "viewer.json";
  EXPECT_EQ(load_settings(file).camera_mode, CameraMode::FollowEgo) << "no file: the defaults";
  ViewerSettings s;
  s.layers.color = render::PointColoring::Motion;
  s.layers.frames = render::FrameFilter::Predicted;
  s.layers.as_splats = true;
  s.layers.point_size = 4.5f;
  s.layers.hidden_classes.reset();
  s.layers.hidden_classes.set(1);
  s.camera_mode = CameraMode::Fly;
  s.recent = {"/data/a.mp4", "/data/b"};
  s.panels["Layers"] = {40, 30, 260.5f, 300};
  save_settings(s, file);
  const ViewerSettings back = load_settings(file);
  EXPECT_EQ(back.layers.color, render::PointColoring::Motion);
  EXPECT_EQ(back.layers.frames, render::FrameFilter::Predicted);
  EXPECT_TRUE(back.layers.as_splats);
  EXPECT_FLOAT_EQ(back.layers.point_size, 4.5f);
  EXPECT_EQ(back.layers.hidden_classes, s.layers.hidden_classes);
  EXPECT_EQ(back.camera_mode, CameraMode::Fly);
  EXPECT_EQ(back.recent, s.recent);
  ASSERT_EQ(back.panels.size(), 1u);
  EXPECT_TRUE(same_place(back.panels.at("Layers"), s.panels["Layers"]));
}

TEST(UiViewerSettings, APanelBoxThatIsNotFourNumbersWithASizeIsDropped) {
  const fs::path dir = test::scratch_dir("viewer_settings_panels");
  std::ofstream(dir / "viewer.json")
      << R"({"panels": {"Layers": [1, 2, 3, 4], "Frame": [1, 2, 0, 4], "Timeline": [1, 2, 3], "Help": "x",)"
      << R"( "Export": [1, "2", 3, 4]}})";
  const ViewerSettings s = load_settings(dir / "viewer.json");
  ASSERT_EQ(s.panels.size(), 1u);
  EXPECT_TRUE(same_place(s.panels.at("Layers"), {1, 2, 3, 4}));
}

TEST(UiViewerSettings, ABadFileGivesTheDefaults) {
  const fs::path dir = test::scratch_dir("viewer_settings_bad");
  const ViewerSettings defaults;
  for (const std::string text : {"not json", "[1, 2]", R"({"layers": {"color": 99, "point_size": 1e9}, "camera_mode": -3})"}) {
    std::ofstream(dir / "viewer.json") << text;
    const ViewerSettings s = load_settings(dir / "viewer.json");
    EXPECT_EQ(s.layers.color, defaults.layers.color) << text;
    EXPECT_LE(s.layers.point_size, 10.0f) << text;
    EXPECT_EQ(s.camera_mode, defaults.camera_mode) << text;
  }
}

TEST(UiViewerSettings, RecentFilesLatestFirstWithoutDuplicates) {
  std::vector<std::string> recent;
  for (int i = 0; i < 12; ++i) remember_recent(recent, "/clips/c" + std::to_string(i) + ".mp4");
  ASSERT_EQ(recent.size(), kRecentFiles);
  EXPECT_EQ(recent.front(), "/clips/c11.mp4");
  remember_recent(recent, "/clips/c8.mp4");
  EXPECT_EQ(recent.front(), "/clips/c8.mp4");
  EXPECT_EQ(std::count(recent.begin(), recent.end(), "/clips/c8.mp4"), 1);
  EXPECT_EQ(recent.size(), kRecentFiles);
  remember_recent(recent, "relative/clip.mp4");
  EXPECT_TRUE(fs::path(recent.front()).is_absolute());
}

}  // namespace
}  // namespace lfg::ui
