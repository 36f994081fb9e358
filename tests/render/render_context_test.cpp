// Contexts and read-back under OSMesa (no display needed).
#include <gtest/gtest.h>

#include "recon/error.h"
#include "render/framebuffer.h"
#include "render/gl_context.h"

namespace lfg::render {
namespace {

TEST(RenderContext, OsmesaGivesCoreContextWithStrings) {
  auto ctx = create_offscreen_context(ContextKind::OSMesa);
  const ContextInfo info = ctx->info();
  EXPECT_NE(info.version, "(null)");
  EXPECT_NE(info.version.find("Core"), std::string::npos) << info.version;
  EXPECT_NE(info.renderer, "(null)");
}

TEST(RenderContext, ClearColourReadsBackTopRowFirst) {
  auto ctx = create_offscreen_context(ContextKind::OSMesa);
  Framebuffer fb(8, 4);
  fb.bind();
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);  // paint the top row (GL row 3) green
  glScissor(0, 3, 8, 1);
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const cv::Mat img = fb.read_rgba();
  ASSERT_EQ(img.rows, 4);
  ASSERT_EQ(img.cols, 8);
  EXPECT_EQ(img.at<cv::Vec4b>(0, 0), cv::Vec4b(0, 255, 0, 255));
  EXPECT_EQ(img.at<cv::Vec4b>(3, 7), cv::Vec4b(255, 0, 0, 255));
}

TEST(RenderContext, ImpossibleVersionIsAClearError) {
  try {
    create_offscreen_context(ContextKind::OSMesa, {9, 9});
    FAIL() << "a GL 9.9 context was created";
  } catch (const NoGlContext& e) {  // what the GL tests skip on
    EXPECT_NE(std::string(e.what()).find("9.9"), std::string::npos) << e.what();
  }
}

TEST(RenderContext, WindowWithoutDisplayIsAClearError) {
  if (std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY")) GTEST_SKIP() << "a display is present";
  EXPECT_THROW(create_window_context("test", 32, 32, {}, false), NoGlContext);
}

}  // namespace
}  // namespace lfg::render
