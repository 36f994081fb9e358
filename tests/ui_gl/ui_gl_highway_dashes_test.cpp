// Issue 31's metric-scale goal on a real clip, measured in the viewer: the highway clip run with
// `--camera-height 1.5`, opened in the headless viewer, seen from straight above, and the measuring tool
// clicked on the starts of the dashed lane line's dashes. A US interstate's dashes repeat every 12 m
// (3 m of line, 9 m of gap); the goal is within 20 %. Skipped, saying so, without the clip.
//
// Where to click is found from the scene's own points, as a person finds it by eye: the road points of
// lane paint (bright and grey) in a band along the drive, binned every 0.25 m along it; a dash is a run of
// 2 to 5 m of bins, and the band is the one beside the path with the most of them. The fused paint is
// not perfect (windows chained with slightly different scales put some dashes twice, a few metres
// apart), so, as a person counts the dashes and skips the smeared copies, the dashes are fitted to a
// regular lattice (below), the clicks go to its first and last dash, and the period is the distance
// the tool measures over the number of periods between them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "recon/fusion/scene_io.h"
#include "tests/common/test_support.h"
#include "tests/ui_gl/headless_viewer.h"
#include "ui/measure.h"
#include <imgui.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace lfg::ui {
namespace {

struct Dash {
  float start = 0, end = 0;         // along the drive, scene units
  Eigen::Vector3f first_point{0, 0, 0};  // its paint point nearest its start
};

std::vector<Dash> lane_dashes(const Scene4D& scene, const Eigen::Vector3f& up) {
  std::vector<Eigen::Vector3f> path;
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future) path.push_back(c.cam_to_world.topRightCorner<3, 1>());
  Eigen::Vector3f forward = path.back() - path.front();
  forward = (forward - up * forward.dot(up)).normalized();
  const Eigen::Vector3f right = forward.cross(up);
  struct Paint {
    float along, across;
    Eigen::Vector3f p;
  };
  std::vector<Paint> paint;
  const PointCloud& c = scene.static_cloud;
  for (size_t i = 0; i < c.size(); ++i) {
    const auto& rgb = c.color[i];
    const int lo = std::min({rgb[0], rgb[1], rgb[2]}), hi = std::max({rgb[0], rgb[1], rgb[2]});
    if (c.label[i] != static_cast<uint8_t>(SemanticClass::Road) || lo <= 150 || hi - lo >= 40) continue;
    const Eigen::Vector3f d = c.position[i] - path.front();
    paint.push_back({d.dot(forward), d.dot(right), c.position[i]});
  }
  const float length = (path.back() - path.front()).dot(forward), bin = 0.25f;
  std::vector<Dash> best;
  for (float centre = -2.4f; centre <= 2.4f; centre += 0.2f) {
    const int bins = static_cast<int>(length / bin) + 1;
    std::vector<int> count(bins, 0);
    for (const Paint& q : paint)
      if (std::abs(q.across - centre) < 0.7f && q.along >= 0 && q.along < length) ++count[static_cast<int>(q.along / bin)];
    std::vector<Dash> dashes;
    for (int i = 0; i < bins;) {
      if (count[i] < 2) {
        ++i;
        continue;
      }
      int j = i;  // gaps of up to two bins bridged
      while (j < bins && (count[j] >= 2 || (j + 1 < bins && count[j + 1] >= 2) || (j + 2 < bins && count[j + 2] >= 2))) ++j;
      const float start = i * bin, end = j * bin;
      if (end - start >= 2 && end - start <= 5) {
        Dash d{start, end, {}};
        float nearest = 1e9f;
        for (const Paint& q : paint)
          if (std::abs(q.across - centre) < 0.7f && q.along >= start && q.along - start < nearest)
            nearest = q.along - start, d.first_point = q.p;
        dashes.push_back(d);
      }
      i = j + 1;
    }
    if (dashes.size() > best.size()) best = dashes;
  }
  return best;
}

std::string fmt(const Eigen::Vector3f& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return text;
}

// STEPS wheel steps (1.15x each, in: positive) over world point P's pixel, four a frame, then frames
// until the view settles.
void zoom_at(test::HeadlessViewer& h, const Eigen::Vector3f& p, float steps) {
  float x = 0, y = 0;
  for (float done = 0; std::abs(done) < std::abs(steps);) {
    const float now = std::copysign(std::min(4.0f, std::abs(steps - done)), steps);
    const render::Camera cam = h.viewer().last_camera();
    const auto pixel = cam.project(p);
    ASSERT_TRUE(pixel && pixel->x() > 0 && pixel->x() < cam.width && pixel->y() > 0 && pixel->y() < cam.height)
        << fmt(p) << " is off the view";
    x = h.viewer().layout().left + pixel->x(), y = pixel->y();
    ImGui::GetIO().MouseWheel = now;
    h.step(x, y, false);
    done += now;
  }
  for (int i = 0; i < 15; ++i) h.step(x, y, false);
}

TEST(UiGlHighwayDashes, TheDashedLineRepeatsEvery12MetresInTheViewersMeasuringTool) {
  const auto clip = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(clip);
  LFG_REQUIRE_FILE(test::lfg4d_binary());
  const auto dir = test::scratch_dir("ui_gl_highway_dashes");
  std::string log;
  ASSERT_EQ(test::run_command(test::lfg4d_binary().string() + " run " + clip.string() +
                                  " --camera-height 1.5 --no-export --out " + (dir / "run").string(),
                              &log),
            0)
      << log;
  Scene4D scene = fusion::load_scene(dir / "run");
  ASSERT_TRUE(scene.metric());
  const std::vector<Dash> dashes = lane_dashes(scene, scene_up(scene));
  ASSERT_GE(dashes.size(), 6u) << "the dashed line is in the fused road";
  // The lattice the dashes keep: the period P and first dash that put the most dashes within 1 m of a
  // lattice node, less half the nodes between the first and last such dash that have none (a half period
  // would hold every dash and leave every other node empty). P is searched from 6 to 20 m.
  struct Row {
    double score = -1e9, period = 0;
    size_t first = 0, last = 0;
  } row;
  for (double period = 6; period <= 20; period += 0.05)
    for (size_t a = 0; a < dashes.size(); ++a) {
      int matched = 0;
      size_t last = a;
      for (size_t b = a; b < dashes.size(); ++b) {
        const double k = (dashes[b].start - dashes[a].start) / period;
        if (std::abs(k - std::round(k)) * period < 1.0) ++matched, last = b;
      }
      const double nodes = std::round((dashes[last].start - dashes[a].start) / period) + 1;
      const double score = matched - 0.5 * (nodes - matched);
      if (score > row.score) row = {score, period, a, last};
    }
  const size_t first = row.first, last = row.last;
  const long periods = std::lround((dashes[last].start - dashes[first].start) / row.period);
  std::printf("[ highway dashes ] %zu dashes, starts (m along the drive):", dashes.size());
  for (const Dash& d : dashes) std::printf(" %.1f", d.start);
  std::printf("; their lattice %.2f m; clicked dashes %zu and %zu, %ld periods apart\n", row.period, first, last, periods);
  ASSERT_GE(periods, 4) << "the clicks span at least four periods";

  auto h = test::make_headless_viewer();
  if (!h) GTEST_SKIP() << "no OSMesa context";
  Viewer& v = h->viewer();
  v.show(from_scene(std::move(scene), "highway"));
  v.state().camera_mode = CameraMode::Orbit;
  // Only the road drawn, as a user unticks the other classes to click lane paint: seen from above, the
  // first point along a ray is otherwise often a tree's or a verge's, which the model put over the road.
  v.state().layers.hidden_classes.set();
  v.state().layers.hidden_classes.reset(static_cast<int>(SemanticClass::Road));
  h->idle();
  h->idle();
  // Straight from above: drag down across the 3D view (0.3 degrees of elevation a pixel) until it looks down.
  const float x = v.layout().left + 30;
  for (int k = 0; k < 4 && v.last_camera().forward().dot(-scene_up(v.scene()->scene)) < 0.99f; ++k) {
    h->step(x, 20, false);
    for (int i = 1; i <= 10; ++i) h->step(x, 20 + 25 * i, true);
    h->step(x, 270, false);
    h->idle();
  }
  ASSERT_GT(v.last_camera().forward().dot(-scene_up(v.scene()->scene)), 0.99f) << "the view looks straight down";

  h->step(0, 0, false, GLFW_KEY_M);
  ASSERT_TRUE(v.state().measure.active);
  h->idle();
  // The measure panel opens over the view: moved by its title bar over the frame panel.
  h->drag_window_of("measure (M)", 650);

  // Each end clicked close up, as a person zooms in on a dash (the wheel over it): from the whole
  // drive's height a click's few pixels of tolerance span metres of road.
  for (const size_t k : {first, last}) {
    zoom_at(*h, dashes[k].first_point, 18);
    const render::Camera cam = v.last_camera();
    const auto pixel = cam.project(dashes[k].first_point);
    ASSERT_TRUE(pixel && pixel->x() > 0 && pixel->x() < cam.width && pixel->y() > 0 && pixel->y() < cam.height)
        << "dash " << k << " is off the view";
    const float px = v.layout().left + pixel->x(), py = pixel->y();
    h->step(px, py, false);
    h->step(px, py, true);
    h->step(px, py, false);
    zoom_at(*h, dashes[k].first_point, -18);
  }
  ASSERT_EQ(v.state().measure.measurements().size(), 1u) << "both clicks picked a point";
  const Measurement& m = v.state().measure.measurements()[0];
  std::printf("[ highway dashes ] clicked %s and %s; meant %s and %s\n", fmt(m.a.position).c_str(), fmt(m.b.position).c_str(),
              fmt(dashes[first].first_point).c_str(), fmt(dashes[last].first_point).c_str());
  const double period = m.along_ground / static_cast<double>(periods);
  std::printf("[ highway dashes ] the tool: %s between the starts of dashes %zu and %zu (%.2f m along the ground): "
              "a period of %.2f m\n",
              v.state().measure.note().c_str(), first, last, m.along_ground, period);
  EXPECT_NEAR(period, 12.0, 0.2 * 12.0);
}

}  // namespace
}  // namespace lfg::ui
