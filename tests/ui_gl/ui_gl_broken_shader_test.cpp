// A viewer whose shader does not compile fails its tests: the viewer's constructor throws the compiler's
// complaint, and the headless harness lets it through instead of skipping (it skips only when no OSMesa
// context can be made).
#include <gtest/gtest.h>

#include "recon/error.h"
#include "render/shader_sources.h"
#include "tests/ui_gl/headless_viewer.h"

namespace lfg::ui {
namespace {

constexpr const char* kNotGlsl = "#version 330 core\nvoid main() { this is not GLSL }\n";

bool names_the_broken_shader(const Error& e) {
  return std::string(e.what()).find("shaders/points.frag.glsl: does not compile") != std::string::npos;
}

TEST(UiGlBrokenShader, TheViewersConstructorReportsIt) {
  const auto context = test::make_osmesa_context_or_null();
  if (!context) GTEST_SKIP() << "no OSMesa context";
  ImGuiSession session(nullptr, test::HeadlessViewer::kWidth, test::HeadlessViewer::kHeight);
  const render::ShaderSourceOverride broken("points.frag.glsl", kNotGlsl);
  try {
    Viewer viewer(ViewerOptions{});
    FAIL() << "a viewer was built with a points shader that does not compile";
  } catch (const Error& e) {
    EXPECT_TRUE(names_the_broken_shader(e)) << e.what();
  }
}

TEST(UiGlBrokenShader, TheHarnessFailsInsteadOfSkipping) {
  if (!test::make_osmesa_context_or_null()) GTEST_SKIP() << "no OSMesa context";
  {
    const render::ShaderSourceOverride broken("points.frag.glsl", kNotGlsl);
    try {
      const auto h = test::make_headless_viewer();
      FAIL() << (h ? "a headless viewer was made" : "the harness would have skipped the test")
             << " with a points shader that does not compile";
    } catch (const Error& e) {
      EXPECT_TRUE(names_the_broken_shader(e)) << e.what();
    }
  }
  EXPECT_NE(test::make_headless_viewer(), nullptr) << "with the embedded shader back, the viewer builds";
}

}  // namespace
}  // namespace lfg::ui
