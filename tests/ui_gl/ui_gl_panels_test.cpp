// The viewer's panels and dialogs driven headless with synthetic clicks: the frame panel's overlays and
// the dashed red outline of a predicted frame (pixel checks), the export dialog writing every format
// (read back), the screenshot button, the help overlay, files dropped on the window, and the hover read-out.
#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>

#include "recon/fusion/scene_io.h"
#include "recon/prediction_io.h"
#include "render/camera_path.h"
#include "render/color_maps.h"
#include "render/scene_layers.h"
#include "splat/ply_3dgs.h"
#include "splat/ply_header.h"
#include "splat/splat_file.h"
#include "splat/spz_file.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_synthetic_scene.h"
#include "tests/ui_gl/headless_viewer.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {
namespace fs = std::filesystem;
using test::HeadlessViewer;

#define REQUIRE_VIEWER(h) \
  if (!(h)) GTEST_SKIP() << "no OSMesa context"

// The two-window scene with images and per-pixel maps; with PREDICTED_POINTS, a predicted cloud too.
std::shared_ptr<const LoadedScene> scene_with_maps(int predicted_points = 0) {
  auto [scene, prediction] = test::two_window_scene_with_maps({60, 120, 180});
  for (int i = 0; i < predicted_points; ++i) scene.predicted_cloud.push_back({float(i), 1, 8}, {90, 90, 90}, 0, 0.5f);
  LoadedScene loaded = from_scene(std::move(scene), "maps");
  loaded.prediction = std::move(prediction);
  return std::make_shared<const LoadedScene>(std::move(loaded));
}

cv::Vec3b rgb_at(const cv::Mat& rgba, float x, float y) {
  const cv::Vec4b p = rgba.at<cv::Vec4b>(static_cast<int>(y), static_cast<int>(x));
  return {p[0], p[1], p[2]};
}

bool is_predicted_red(const cv::Vec3b& c) {
  const auto red = render::kPredictedColor;
  return std::abs(c[0] - red[0]) < 40 && std::abs(c[1] - red[1]) < 40 && std::abs(c[2] - red[2]) < 40;
}

// Fraction of the pixels along the picture's top and left edges (one pixel inside) in the predicted red.
double red_outline_fraction(const cv::Mat& rgba, const ItemRect& r) {
  int red = 0, total = 0;
  for (float x = r.x0 + 2; x < r.x1 - 2; ++x, ++total) red += is_predicted_red(rgb_at(rgba, x, r.y0 + 1));
  for (float y = r.y0 + 2; y < r.y1 - 2; ++y, ++total) red += is_predicted_red(rgb_at(rgba, r.x0 + 1, y));
  return static_cast<double>(red) / total;
}

// Tolerance for the panel's picture: 6 levels per channel (the 160x96 frame is drawn scaled, with
// linear filtering, inside uniform halves; ImGui adds nothing else there).
void expect_colour(const cv::Vec3b& got, const cv::Vec3b& want, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 6) << what << " channel " << c;
}

cv::Vec3b blend(const cv::Vec3b& image, const render::Rgb8& map) {
  return {static_cast<uchar>((image[0] + map[0] + 1) / 2), static_cast<uchar>((image[1] + map[1] + 1) / 2),
          static_cast<uchar>((image[2] + map[2] + 1) / 2)};
}

TEST(UiGlFramePanel, OverlaysAndTheDashedOutlineOfAPredictedFrame) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(scene_with_maps());
  const cv::Vec3b image(60, 120, 180);
  const test::HalvesMaps m;
  struct Case {
    FrameOverlay overlay;
    render::Rgb8 left, right;
  };
  const Case cases[] = {{FrameOverlay::None, {60, 120, 180}, {60, 120, 180}},
                        {FrameOverlay::Semantic, render::class_color(m.left_class), render::class_color(m.right_class)},
                        {FrameOverlay::Motion, render::magma(m.left_motion), render::magma(m.right_motion)},
                        {FrameOverlay::Depth, render::turbo(0), render::turbo(1)},
                        {FrameOverlay::Confidence, render::magma(m.left_confidence), render::magma(m.right_confidence)}};
  for (const double t : {0.6, 0.5}) {  // frame 6 predicted by window 1, then frame 5 observed
    v.state().timeline.seek(t);
    for (const Case& c : cases) {
      v.state().overlay = c.overlay;
      h->idle();
      h->idle();
      const ItemRect* r = v.item_rect("frame image");
      ASSERT_NE(r, nullptr) << "t " << t;
      const cv::Mat picture = h->picture();
      const std::string what = std::string(kFrameOverlayNames[static_cast<int>(c.overlay)]) + " at t " + std::to_string(t);
      EXPECT_NEAR((r->x1 - r->x0) / (r->y1 - r->y0), 160.0 / 96, 0.02) << what;
      const float y = r->y0 + 0.6f * (r->y1 - r->y0);
      const bool none = c.overlay == FrameOverlay::None;
      expect_colour(rgb_at(picture, r->x0 + 0.25f * (r->x1 - r->x0), y), none ? image : blend(image, c.left), what + " left");
      expect_colour(rgb_at(picture, r->x0 + 0.75f * (r->x1 - r->x0), y), none ? image : blend(image, c.right), what + " right");
      // Dashes of 8 px with 8 px gaps: about half of the edge is red for the predicted frame, none for
      // the observed one.
      const double red = red_outline_fraction(picture, *r);
      if (t == 0.6) {
        EXPECT_GT(red, 0.35) << what;
        EXPECT_LT(red, 0.65) << what;
      } else {
        EXPECT_LT(red, 0.01) << what;
      }
    }
  }
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

size_t ply_vertices(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const splat::PlyHeader header = splat::read_ply_header(in, file.string());
  const splat::PlyElement* vertex = header.find("vertex");
  return vertex ? vertex->count : 0;
}

// A headless viewer whose Export writes into DIR (null without OSMesa: REQUIRE_VIEWER skips).
std::unique_ptr<test::HeadlessViewer> viewer_exporting_to(const fs::path& dir) {
  ViewerOptions options;
  options.export_dir = dir;
  return test::make_headless_viewer(options);
}

// Shows SCENE and opens the export dialog.
void open_export_dialog(test::HeadlessViewer& h, const std::shared_ptr<const LoadedScene>& scene) {
  h.viewer().show(scene);
  h.idle();
  h.click("Export...");
  h.idle();
}

// The follow-camera video (issue 31: "the viewer's Export offers the same"): made a few frames per UI
// frame on the viewer's own context, so the viewer keeps drawing; Cancel leaves nothing; the finished
// file has the frames the clip's span asks for at 30 fps, 960x540.
TEST(UiGlExportDialog, MakesTheFollowVideoBetweenItsFramesAndCancelLeavesNothing) {
  const fs::path dir = test::scratch_dir("ui_gl_export_video") / "out";
  auto h = viewer_exporting_to(dir);
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  const auto loaded = scene_with_maps();
  open_export_dialog(*h, loaded);
  h->click("follow-camera video");
  h->click("Export");
  ASSERT_TRUE(v.state().exporting_video) << v.last_error();
  h->idle();
  ASSERT_NE(v.item_rect("Cancel video"), nullptr) << "the dialog shows the video's progress";
  h->click("Cancel video");
  EXPECT_FALSE(v.state().exporting_video);
  ASSERT_TRUE(h->step_until([&] { return !v.exporting(); }, 60));
  EXPECT_FALSE(fs::exists(dir / "follow.mp4"));

  h->click("Export");
  ASSERT_TRUE(v.state().exporting_video) << v.last_error();
  int ui_frames = 0;
  ASSERT_TRUE(h->step_until([&] { return ++ui_frames, !v.state().exporting_video && !v.exporting(); }, 120));
  EXPECT_EQ(v.last_error(), "");
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  const auto [t0, t1] = render::timeline_span(loaded->scene);
  const int frames = static_cast<int>(std::lround((t1 - t0) * 30));
  cv::VideoCapture video((dir / "follow.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_WIDTH), 960);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_HEIGHT), 540);
  int decoded = 0;
  for (cv::Mat frame; video.read(frame);) ++decoded;
  EXPECT_EQ(decoded, frames);
  std::printf("[ export video ] %d frames of 960x540 in %d UI frames\n", decoded, ui_frames);
  EXPECT_GT(ui_frames, 2) << "made between the viewer's frames, not in one";
}

TEST(UiGlExportDialog, ExportsEveryFormatThatReadsBack) {
  const fs::path dir = test::scratch_dir("ui_gl_export") / "out";
  auto h = viewer_exporting_to(dir);
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  const auto loaded = scene_with_maps(6);
  open_export_dialog(*h, loaded);
  // The PLY sequence starts unticked (the slowest export), and so do the compact splat files: tick
  // the sequence and SPZ (the dialog's formats are --format's, splat/export_all.h), then export.
  h->click("PLY sequence of moving splats (splats_sequence/)");
  h->click("spz");
  h->click("Export");
  ASSERT_TRUE(h->step_until([&] { return !v.exporting() && !v.exported().empty(); }, 60)) << v.last_error();
  EXPECT_EQ(v.last_error(), "");
  std::set<std::string> names;
  for (const auto& f : v.exported()) names.insert(f.path.filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"splats_static.ply", "splats_static.splat", "splats_static.spz",
                                          "splats_sequence", "cloud_static.ply", "cloud_predicted.ply",
                                          "cloud_dynamic.ply", "scene.glb", "trajectory_observed.txt",
                                          "trajectory_predicted.txt", "colmap"}));
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();

  const Scene4D& scene = loaded->scene;
  const size_t n_static = loaded->splats.static_gaussians.size();
  EXPECT_EQ(splat::read_spz(dir / "splats_static.spz").size(), n_static);
  ASSERT_EQ(n_static, scene.static_cloud.size());
  EXPECT_EQ(splat::read_3dgs_ply(dir / "splats_static.ply").gaussians.size(), n_static);
  EXPECT_EQ(splat::read_splat_file(dir / "splats_static.splat").size(), n_static);
  size_t sequence_files = 0, moving_splats = 0;
  for (const auto& entry : fs::directory_iterator(dir / "splats_sequence")) {
    const size_t splats = splat::read_3dgs_ply(entry.path()).gaussians.size();
    EXPECT_LT(splats, n_static) << entry.path() << ": the moving splats only, the static world is splats_static.ply";
    moving_splats += splats;
    ++sequence_files;
  }
  EXPECT_GE(sequence_files, 1u);
  EXPECT_GT(moving_splats, 0u);
  EXPECT_EQ(ply_vertices(dir / "cloud_static.ply"), scene.static_cloud.size());
  EXPECT_EQ(ply_vertices(dir / "cloud_predicted.ply"), scene.predicted_cloud.size());
  // The GLB: what a glTF loader makes of it.
  Assimp::Importer importer;
  const aiScene* glb = importer.ReadFile((dir / "scene.glb").string(), 0);
  ASSERT_NE(glb, nullptr) << importer.GetErrorString();
  EXPECT_GE(glb->mNumMeshes, 2u);
  // TUM: one "t x y z qx qy qz qw" line per observed and per predicted camera.
  size_t observed = 0, predicted = 0;
  for (const auto& cam : scene.cameras) (cam.is_future ? predicted : observed)++;
  for (const auto& [file, count] : {std::pair{"trajectory_observed.txt", observed}, {"trajectory_predicted.txt", predicted}}) {
    const auto rows = lines_of(dir / file);
    EXPECT_EQ(rows.size(), count) << file;
    for (const auto& row : rows) {
      std::istringstream in(row);
      double x;
      int values = 0;
      while (in >> x) ++values;
      EXPECT_EQ(values, 8) << file << ": " << row;
    }
  }
  // COLMAP text model: a camera per line, two lines per image.
  const fs::path sparse = dir / "colmap" / "sparse" / "0";
  EXPECT_GE(lines_of(sparse / "cameras.txt").size(), 1u);
  EXPECT_EQ(lines_of(sparse / "images.txt").size() % 2, 0u);
  EXPECT_GE(lines_of(sparse / "images.txt").size(), 2u);
  EXPECT_TRUE(fs::exists(sparse / "points3D.txt"));
  EXPECT_NE(v.status().find("exported 11 files"), std::string::npos) << v.status();
}

TEST(UiGlExportDialog, AFolderThatCannotBeWrittenIsAnErrorNamingIt) {
  const fs::path file = test::scratch_dir("ui_gl_export_error") / "a file";
  std::ofstream(file) << "not a folder";
  auto h = viewer_exporting_to(file / "out");
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  open_export_dialog(*h, scene_with_maps());
  h->click("Export");
  ASSERT_TRUE(h->step_until([&] { return !v.exporting() && !v.last_error().empty(); }, 30)) << v.status();
  EXPECT_NE(v.last_error().find(file.string()), std::string::npos) << v.last_error();
  EXPECT_TRUE(v.exported().empty());
}

TEST(UiGlScreenshotButton, WritesTheThreeDViewAsAPng) {
  const fs::path dir = test::scratch_dir("ui_gl_screenshot_button");
  ViewerOptions options;
  options.screenshot_dir = dir;
  auto h = test::make_headless_viewer(options);
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->idle();
  h->click("Screenshot");
  ASSERT_TRUE(h->step_until([&] { return !v.saving_screenshot() && v.status().rfind("screenshot: ", 0) == 0; }, 30))
      << v.status() << v.last_error();
  const fs::path png = v.status().substr(std::string("screenshot: ").size());
  EXPECT_EQ(png.parent_path(), dir);
  const cv::Mat shot = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty()) << png;
  const ViewerLayout& l = v.layout();
  EXPECT_EQ(shot.cols, static_cast<int>(HeadlessViewer::kWidth - l.left - l.right));
  EXPECT_EQ(shot.rows, static_cast<int>(HeadlessViewer::kHeight - l.bottom));
  cv::Scalar mean, stddev;
  cv::meanStdDev(shot, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 5) << "a flat screenshot: " << png;
}

bool window_shown(const char* name) {
  const ImGuiWindow* w = ImGui::FindWindowByName(name);
  return w && w->Active && !w->Hidden;
}

TEST(UiGlHelpOverlay, TheQuestionMarkOpensItAndHOrItsCloseButtonCloseIt) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->idle();
  EXPECT_FALSE(window_shown("Help"));
  h->click("?");
  h->idle();
  h->idle();
  EXPECT_TRUE(v.state().show_help);
  EXPECT_TRUE(window_shown("Help"));
  const ImGuiWindow* help = ImGui::FindWindowByName("Help");
  // Every action's keys and every mouse gesture have a row of about 17 pixels.
  std::set<Action> actions;
  for (const auto& s : shortcuts()) actions.insert(s.action);
  EXPECT_GT(help->Size.y, 17.0f * (actions.size() + 7)) << "the table of keys is missing";
  h->step(0, 0, false, GLFW_KEY_H);
  h->idle();
  EXPECT_FALSE(v.state().show_help);
  EXPECT_FALSE(window_shown("Help"));
  // Its own Close button closes it as well (in this small window the overlay covers the "?").
  h->click("?");
  h->idle();
  h->idle();
  ASSERT_TRUE(v.state().show_help);
  h->click("Close help");
  h->idle();
  EXPECT_FALSE(v.state().show_help);
  EXPECT_FALSE(window_shown("Help"));
}

// The open dialog lists the files opened before (kept between runs, ui/viewer_settings.h); clicking
// one opens it, and it moves to the top of the list.
TEST(UiGlOpenDialog, ARecentFileOpensWithAClick) {
  const fs::path dir = test::scratch_dir("ui_gl_recent") / "scene";
  fusion::save_scene(test::make_two_window_scene(), dir);
  ViewerOptions options;
  options.recent = {"/nowhere/older.mp4", fs::absolute(dir).string()};
  auto h = test::make_headless_viewer(options);
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  h->idle();
  h->click("Open...");
  h->idle();
  h->click("recent " + fs::absolute(dir).string());
  ASSERT_TRUE(h->wait_for_load()) << v.last_error();
  EXPECT_TRUE(v.has_scene()) << v.last_error();
  ASSERT_FALSE(v.recent().empty());
  EXPECT_EQ(v.recent().front(), fs::absolute(dir).string());
  EXPECT_EQ(v.recent().size(), 2u);
}

// Every key tap reaches the viewer at 2 frames a second (issue 14's goal), even when several taps come
// between two frames: the session's queue hands ImGui one press or release per key per frame. Without
// it (the key set down and up before the frame, as the GLFW backend did) ImGui never sees the tap.
TEST(UiGlKeys, EveryTapRegistersAtTwoFramesASecond) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->frame(0.5);
  ImGuiIO& io = ImGui::GetIO();
  io.KeysDown[GLFW_KEY_RIGHT] = true;  // the old way: down and up between two frames
  io.KeysDown[GLFW_KEY_RIGHT] = false;
  h->frame(0.5);
  EXPECT_NEAR(v.state().timeline.time(), 0.0, 1e-9) << "ImGui 1.86 drops a tap shorter than a frame";
  auto tap = [&](int key) {
    h->session().push({InputEvent::Kind::Key, key, 0, GLFW_PRESS, 0, 0, 0});
    h->session().push({InputEvent::Kind::Key, key, 0, GLFW_RELEASE, 0, 0, 0});
  };
  for (int i = 0; i < 3; ++i) {  // one tap between each two frames
    tap(GLFW_KEY_RIGHT);
    h->frame(0.5);
    h->frame(0.5);
  }
  EXPECT_NEAR(v.state().timeline.time(), 0.3, 1e-9) << "three taps, three frames forward";
  for (int i = 0; i < 2; ++i) tap(GLFW_KEY_RIGHT);  // two taps between the same two frames
  tap(GLFW_KEY_LEFT);
  for (int i = 0; i < 6; ++i) h->frame(0.5);
  EXPECT_NEAR(v.state().timeline.time(), 0.4, 1e-9) << "two forward and one back, in order";
  EXPECT_FALSE(h->session().input_pending());
}

// Esc closes what is open, one thing a press, and quits when nothing is.
TEST(UiGlKeys, EscClosesTheOpenDialogThenQuits) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  h->idle();
  h->click("Export...");
  h->idle();
  ASSERT_TRUE(window_shown("Export"));
  h->step(0, 0, false, GLFW_KEY_ESCAPE);
  h->idle();
  EXPECT_FALSE(window_shown("Export"));
  EXPECT_FALSE(v.state().quit_requested);
  h->step(0, 0, false, GLFW_KEY_ESCAPE);
  EXPECT_TRUE(v.state().quit_requested);
}

// Motion colouring explains itself: the legend's orange "moving" swatch is in the view's bottom-left
// corner, and RGB colouring has no legend there.
TEST(UiGlLegend, MotionColouringShowsItsLegend) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  v.show(from_scene(test::make_two_window_scene(), "two windows"));
  auto swatch_pixels = [&] {
    h->idle();
    h->idle();
    const cv::Mat rgba = h->picture();
    const cv::Rect corner(static_cast<int>(v.layout().left), rgba.rows - static_cast<int>(v.layout().bottom) - 40, 200, 40);
    int n = 0;
    for (int y = corner.y; y < corner.y + corner.height; ++y)
      for (int x = corner.x; x < corner.x + corner.width; ++x) {
        const cv::Vec4b p = rgba.at<cv::Vec4b>(y, x);
        n += p[0] == render::kMovingColor[0] && p[1] == render::kMovingColor[1] && p[2] == render::kMovingColor[2];
      }
    return n;
  };
  EXPECT_EQ(swatch_pixels(), 0);
  v.state().layers.color = render::PointColoring::Motion;
  EXPECT_GT(swatch_pixels(), 50) << "a 12x12 swatch is about 100 pixels";
}

TEST(UiGlDrop, DroppedFilesOpenTheFirstAndABadOneIsAnErrorNamingIt) {
  const fs::path dir = test::scratch_dir("ui_gl_drop");
  const fs::path scene_dir = dir / "scene";
  fusion::save_scene(test::make_two_window_scene(), scene_dir);
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  h->idle();
  v.drop({scene_dir.string(), (dir / "second.npz").string()});
  EXPECT_NE(v.status().find("dropped 2 files"), std::string::npos) << v.status();
  ASSERT_TRUE(h->wait_for_load(30));
  ASSERT_TRUE(v.has_scene()) << v.last_error();
  EXPECT_EQ(v.state().timeline.timeline().ticks().size(), test::make_two_window_scene().cameras.size());
  EXPECT_NE(v.status().find(scene_dir.string()), std::string::npos) << v.status();

  const fs::path missing = dir / "missing.npz";
  v.drop({missing.string()});
  ASSERT_TRUE(h->wait_for_load(30));
  EXPECT_NE(v.last_error().find(missing.string()), std::string::npos) << v.last_error();
  EXPECT_TRUE(v.has_scene());  // the scene on screen stays
  v.drop({});  // nothing dropped: nothing happens
  EXPECT_FALSE(v.loading());
}

TEST(UiGlHover, AStillMouseOverAPointShowsWhatItIs) {
  auto h = test::make_headless_viewer();
  REQUIRE_VIEWER(h);
  Viewer& v = h->viewer();
  const LoadedScene loaded = from_scene(test::make_two_window_scene(), "two windows");
  v.show(loaded);
  h->idle();
  h->idle();
  // A drawn static point on screen, through the camera the view just used.
  const render::Camera& cam = v.last_camera();
  std::optional<Eigen::Vector3f> pixel;
  for (size_t i = 0; i < loaded.scene.static_cloud.size() && !pixel; ++i)
    if (loaded.scene.static_cloud.label[i] != static_cast<uint8_t>(SemanticClass::Sky)) {
      pixel = cam.project(loaded.scene.static_cloud.position[i]);
      if (pixel && (pixel->x() < 10 || pixel->y() < 30 || pixel->x() > cam.width - 10 || pixel->y() > cam.height - 10))
        pixel.reset();
    }
  ASSERT_TRUE(pixel) << "no static point on screen";
  EXPECT_FALSE(window_shown("##Tooltip_00"));
  for (int i = 0; i < 3; ++i) h->step(v.layout().left + pixel->x(), pixel->y(), false);
  EXPECT_TRUE(window_shown("##Tooltip_00")) << "no read-out over the point at " << pixel->transpose();
}

}  // namespace
}  // namespace lfg::ui
