// `lfg4d render` draws what the viewer's 3D view shows (issue 14): for one fused scene, time and camera
// the PNG of `render` and the view's framebuffer match pixel for pixel (the golden images' tolerance:
// at most 0.1 % of pixels differ by more than 2 levels), with points, another colouring, splats, and
// through a frame's camera without overlays. Both build their layers with render/scene_layers.h and
// take what is current at t from recon/scene_at_time.h; this checks that nothing else differs (the
// viewer's split into static and time renderers, its kept static image, the hold of instances).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/fusion/scene_io.h"
#include "recon/scene_at_time.h"
#include "render/camera_spec.h"
#include "render/gl_context.h"
#include "splat/init_from_scene.h"
#include "tests/common/test_support.h"
#include "tests/render/render_test_support.h"
#include "ui/scene_view.h"
#include "ui/timeline.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name, flags;  // flags of `lfg4d render` besides scene, camera, time, size and out
  std::string camera;
  double time;
  render::LayerOptions layers;  // the same picture as the viewer's layers panel sets it
};

TEST(UiGlRenderMatchesView, RenderDrawsTheViewersPicture) {
  std::unique_ptr<render::GlContext> context;
  try {
    context = render::create_offscreen_context(render::ContextKind::OSMesa);
  } catch (const render::NoGlContext& e) {
    GTEST_SKIP() << "no OSMesa context: " << e.what();
  }
  const fs::path dir = test::scratch_dir("render_matches_view");
  const std::string bin = test::lfg4d_binary().string();
  std::string output;
  ASSERT_TRUE(fs::exists(test::fused_synthetic_scene(dir, 5, 8, "112x56") / "scene.json"));

  auto scene = std::make_shared<ui::LoadedScene>();
  scene->scene = fusion::load_scene(dir / "scene");
  scene->splats = splat::init_from_scene(scene->scene);  // as the viewer loads a scene folder
  ASSERT_FALSE(scene->scene.instances.empty()) << "the synthetic street has moving cars";
  const double hold = ui::Timeline::from_scene(scene->scene).period();
  EXPECT_DOUBLE_EQ(hold, frame_period(scene->scene)) << "render holds instances as long as the timeline does";

  // Through a frame's camera render draws splats by default (--draw auto: points would leave gaps).
  render::LayerOptions motion, splats, through_frame;
  motion.color = render::PointColoring::Motion;
  splats.as_splats = true;
  through_frame.cameras = through_frame.trajectory = through_frame.grid = through_frame.instances = false;
  through_frame.as_splats = true;
  const std::vector<Case> cases = {{"points", "", "orbit:30,30,1.2x", 0.35, {}},
                                   {"motion", "--color motion", "orbit:-40,20,1x", 0.5, motion},
                                   {"splats", "--draw splats", "orbit:30,30,1.2x", 0.35, splats},
                                   {"frame", "", "frame:3", 0.3, through_frame}};
  const int width = 320, height = 180;
  ui::SceneView view;
  view.set_scene(scene);
  for (const Case& c : cases) {
    const fs::path png = dir / (c.name + ".png");
    ASSERT_EQ(test::run_command(bin + " render --gl osmesa --scene " + (dir / "scene").string() + " --camera " + c.camera +
                                    " --time " + std::to_string(c.time) + " --image-size 320x180 " + c.flags + " --out " +
                                    png.string(),
                                &output),
              0)
        << c.name << ": " << output;
    const cv::Mat rendered = cv::imread(png.string(), cv::IMREAD_COLOR);  // BGR

    context->make_current();
    ui::ViewerState state;
    state.layers = c.layers;
    const VisibleAt visible = visible_at(scene->scene, c.time, FramePreference::Observed, hold);
    const render::Camera camera = render::parse_camera_spec(c.camera, scene->scene, c.time, width, height).camera;
    view.render(state, visible, c.time, camera, true);
    cv::Mat shown;
    cv::cvtColor(view.read_rgba(), shown, cv::COLOR_RGBA2BGR);
    ASSERT_EQ(shown.size(), rendered.size()) << c.name;
    const render::test::ImageDiff d = render::test::compare(shown, rendered, 2);
    EXPECT_LE(d.fraction_over, 0.001) << c.name << ": " << d.fraction_over * 100
                                      << "% of pixels differ by more than 2 (max " << d.max << ")";
    double mean = cv::mean(rendered)[0] + cv::mean(rendered)[1] + cv::mean(rendered)[2];
    EXPECT_GT(mean, 10) << c.name << ": the picture is not empty";
  }
}

}  // namespace
}  // namespace lfg
