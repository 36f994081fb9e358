// The measuring tool driven headless: M turns it on, clicks on the drawn points of a known metric street
// (tests/ui/ui_metric_street.h) measure between them and to the road, the ruler is drawn in the 3D view
// in its colour, and Clear takes it away. And its measures on the synthetic world's ground truth fused
// by `lfg4d fuse` (metres), against the world's own numbers.
#include <gtest/gtest.h>
#include <imgui.h>

#include <opencv2/core.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/instance_track.h"
#include "recon/synth/street.h"
#include "tests/common/test_support.h"
#include "tests/ui/ui_metric_street.h"
#include "tests/ui_gl/headless_viewer.h"
#include "ui/ruler.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {

using test::road_y;

// Pixels of a picture (RGBA, rows top to bottom) in the ruler's colour.
int ruler_pixels(const cv::Mat& picture) {
  int n = 0;
  for (int y = 0; y < picture.rows; ++y)
    for (int x = 0; x < picture.cols; ++x) {
      const cv::Vec4b p = picture.at<cv::Vec4b>(y, x);
      if (std::abs(p[0] - kRulerColor[0]) < 12 && std::abs(p[1] - kRulerColor[1]) < 12 && std::abs(p[2] - kRulerColor[2]) < 12) ++n;
    }
  return n;
}

class Clicker {
 public:
  explicit Clicker(test::HeadlessViewer& h) : h_(h) {}
  // Clicks (press, release) where the world point P is on screen in the last frame's 3D view.
  void click(const Eigen::Vector3f& p) {
    const render::Camera cam = h_.viewer().last_camera();
    const auto pixel = cam.project(p);
    ASSERT_TRUE(pixel.has_value());
    ASSERT_TRUE(pixel->x() > 0 && pixel->x() < cam.width && pixel->y() > 0 && pixel->y() < cam.height)
        << "off the view: " << pixel->transpose();
    const float x = h_.viewer().layout().left + pixel->x(), y = pixel->y();
    h_.step(x, y, false);
    h_.step(x, y, true);
    h_.step(x, y, false);
  }

 private:
  test::HeadlessViewer& h_;
};

TEST(UiGlMeasure, ClicksMeasureBetweenPointsAndToTheRoadAndTheRulerIsDrawn) {
  auto h = test::make_headless_viewer();
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  // A 2 m grid of road points: far enough apart on screen that a click picks the one under it.
  v.show(from_scene(test::metric_street(2.0f), "metric street"));
  v.state().camera_mode = CameraMode::Orbit;  // the whole street in view
  h->idle();
  h->idle();
  // The 3D view's own image holds the rulers the renderer drew; the window's picture also their labels.
  const int before = ruler_pixels(v.scene_view().read_rgba());
  h->step(0, 0, false, GLFW_KEY_M);
  ASSERT_TRUE(v.state().measure.active) << "M turns the measuring tool on";
  ASSERT_NE(v.item_rect("two points"), nullptr) << "the measure panel shows its modes";
  // In this small window it covers the far street: drag it by its title bar over the frame panel, as a
  // user would (once it has its place: an auto-sized window knows its size a frame after it opens).
  h->idle();
  h->drag_window_of("measure (M)", 650);
  ASSERT_GT(v.item_rect("measure (M)")->x0, v.layout().left + v.last_camera().width) << "the window moved off the view";

  // Two road points 12 m apart along the street (clear of the car points mislabelled road at x = 0..1.5).
  Clicker clicker(*h);
  const Eigen::Vector3f a(-4, road_y(10), 10), b(-4, road_y(22), 22);
  clicker.click(a);
  ASSERT_TRUE(v.state().measure.pending()) << "the first click picked no point";
  EXPECT_TRUE(v.state().measure.pending()->position.isApprox(a, 1e-4f)) << v.state().measure.pending()->position.transpose();
  EXPECT_EQ(v.state().camera_mode, CameraMode::Orbit) << "a click while measuring flies through no frustum";
  clicker.click(b);
  ASSERT_EQ(v.state().measure.measurements().size(), 1u);
  const Measurement& m = v.state().measure.measurements()[0];
  EXPECT_TRUE(m.b.position.isApprox(b, 1e-4f)) << m.b.position.transpose();
  EXPECT_NEAR(m.distance, 12 * test::kSlope, 1e-3);
  EXPECT_EQ(v.state().measure.note(), "12.0 m");
  h->idle();
  const int with_ruler = ruler_pixels(v.scene_view().read_rgba());
  EXPECT_GT(with_ruler, before + 20) << "the ruler is drawn in its colour";
  EXPECT_GT(ruler_pixels(h->picture()), with_ruler + 20) << "and so is its label";
  ASSERT_NE(v.item_rect("remove measurement 0"), nullptr) << "the panel lists it";

  // The top of the sign post, 2 m straight above the road, to the road.
  ASSERT_NE(v.item_rect("point to road"), nullptr);
  h->click("point to road");
  ASSERT_EQ(v.state().measure.kind, MeasureKind::PointToRoad);
  clicker.click({4, road_y(20) - 2, 20});
  ASSERT_EQ(v.state().measure.measurements().size(), 2u);
  EXPECT_NEAR(v.state().measure.measurements()[1].rise, 2 / test::kSlope, 1e-3);
  EXPECT_EQ(v.state().measure.note(), "2.00 m above the road");

  // The car at 0.2 s, where it drives at 36 km/h: its roof 1.4 m above the road.
  v.state().timeline.seek(0.2);
  h->idle();
  clicker.click({-1.75f, road_y(4) - test::kRoofHeight, 4});
  ASSERT_EQ(v.state().measure.measurements().size(), 3u);
  const Measurement& car = v.state().measure.measurements()[2];
  EXPECT_EQ(car.a.instance, 0) << "the click picked the moving car's point";
  EXPECT_TRUE(car.a.moving);
  EXPECT_EQ(measurement_text(car, v.scene()->scene), "1.40 m above the road; object 0 at 36.0 km/h");

  // Over splats too: the road's splats cover the rulers lying on it, and the rulers are drawn over them.
  v.state().layers.as_splats = true;
  h->idle();
  h->idle();
  ASSERT_GT(v.scene_view().splats_drawn(), 0u);
  EXPECT_GT(ruler_pixels(v.scene_view().read_rgba()), with_ruler) << "three rulers now, over the splats";
  v.state().layers.as_splats = false;

  // Clear takes the rulers away.
  h->idle();
  h->click("Clear measurements");
  EXPECT_TRUE(v.state().measure.measurements().empty());
  h->idle();
  EXPECT_LE(ruler_pixels(v.scene_view().read_rgba()), before);
  // Off again, a click on a point measures nothing.
  h->step(0, 0, false, GLFW_KEY_M);
  EXPECT_FALSE(v.state().measure.active);
  clicker.click(a);
  EXPECT_FALSE(v.state().measure.pending());
}

// The ground truth of synthetic clip 7 (20 frames at 10 Hz) fused into metres: every camera rides 1.55 m
// above the road (the world's camera, SynthOptions without vary_camera) by the road the tool fits to the
// fused road points; the ego drove, from its first frame to its last, the distance its closed-form path
// says; and each well-tracked moving object goes at the speed of one of the world's moving cars.
TEST(UiGlMeasure, TheSyntheticStreetsCameraHeightEgoDistanceAndCarSpeeds) {
  const auto dir = test::scratch_dir("ui_gl_measure_street");
  const int frames = 20;
  ASSERT_TRUE(std::filesystem::exists(test::fused_synthetic_scene(dir, 7, frames, "224x126") / "scene.json"));
  const Scene4D scene = fusion::load_scene(dir / "scene");
  ASSERT_TRUE(scene.metric());
  ASSERT_EQ(scene.cameras.size(), static_cast<size_t>(frames));
  const synth::Street street = synth::build_street(7, frames / 10.0);
  for (const SceneCamera& cam : scene.cameras) {
    const auto m = measure_to_road(scene, {cam.cam_to_world.topRightCorner<3, 1>(), cam.time, -1});
    ASSERT_TRUE(m) << "no road under camera " << cam.frame_index;
    EXPECT_NEAR(m->rise, street.ego.camera_height, 0.02) << "camera " << cam.frame_index;
  }
  const SceneCamera &first = scene.cameras.front(), &last = scene.cameras.back();
  const Measurement drive = measure_between(scene, {first.cam_to_world.topRightCorner<3, 1>(), first.time, -1},
                                            {last.cam_to_world.topRightCorner<3, 1>(), last.time, -1});
  const double truth = std::hypot(street.ego.x(last.time) - street.ego.x(first.time),
                                  street.ego.y(last.time) - street.ego.y(first.time));
  EXPECT_NEAR(drive.distance, truth, 0.01);
  // The world's cars drive at a few speeds about 8 % apart (11.8, 13.0, 15.3, 16.3 m/s for this seed):
  // within 3 % of one is that car's.
  std::vector<float> car_speeds;
  for (const synth::Object& o : street.objects)
    if (o.info.moving && o.info.semantic == SemanticClass::Vehicle && o.speed > 0) car_speeds.push_back(o.speed);
  ASSERT_FALSE(car_speeds.empty());
  int tracked = 0;
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const InstanceTrack track = instance_track(scene.instances[i]);
    if (scene.instances[i].label != static_cast<uint8_t>(SemanticClass::Vehicle) || track.path.size() < 10) continue;
    ++tracked;
    const double t = track.times[track.times.size() / 2];  // the measuring tool's speed at mid-track
    const double speed = *speed_at(track, t);
    float nearest = car_speeds[0];
    for (const float v : car_speeds)
      if (std::abs(v - speed) < std::abs(nearest - speed)) nearest = v;
    EXPECT_NEAR(speed, nearest, 0.03 * nearest) << "object " << i << " at " << t << " s";
  }
  EXPECT_GT(tracked, 0);
}

}  // namespace
}  // namespace lfg::ui
