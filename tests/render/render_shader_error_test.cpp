// A shader that does not compile is an error naming the file and carrying the compiler's log, and the
// test seam that injects one (render::ShaderSourceOverride) puts the embedded source back when it ends.
#include <gtest/gtest.h>

#include "recon/error.h"
#include "render/shader_sources.h"
#include "tests/render/render_test_support.h"

namespace lfg::render {
namespace {

constexpr const char* kNotGlsl = "#version 330 core\nvoid main() { this is not GLSL }\n";

TEST(RenderShaderError, ARendererWhoseShaderDoesNotCompileThrowsWithTheCompilerLog) {
  test::test_renderer();  // the context, current
  {
    const ShaderSourceOverride broken("points.frag.glsl", kNotGlsl);
    try {
      Renderer renderer;
      FAIL() << "a renderer was built with a points shader that does not compile";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("shaders/points.frag.glsl: does not compile: "), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(Renderer()) << "the embedded shader is back once the override ends";
}

TEST(RenderShaderError, AnOverrideOfAShaderThatIsNotEmbeddedIsRefused) {
  EXPECT_THROW(ShaderSourceOverride("no_such.frag.glsl", kNotGlsl), Error);
}

}  // namespace
}  // namespace lfg::render
