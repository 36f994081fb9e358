// EGL with Mesa's surfaceless platform: an offscreen context on the GPU's driver when there is one, else
// llvmpipe. Rendering goes to framebuffer objects (no EGL surface at all).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <string>

#include "recon/error.h"
#include "render/gl_context_backends.h"

namespace lfg::render::detail {
namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", eglGetError());
  return std::string("EGL: ") + what + " failed (" + code + ")";
}

class EglContext : public GlContext {
 public:
  EglContext(EGLDisplay display, EGLContext ctx) : GlContext(ContextKind::Egl), display_(display), ctx_(ctx) {}
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, ctx_);
  }

 private:
  void bind() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) throw Error(egl_error("eglMakeCurrent"));
  }
  void* proc_address(const char* name) override { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

  EGLDisplay display_;
  EGLContext ctx_;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context(GlVersion version) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw NoGlContext("EGL: eglGetPlatformDisplayEXT is not available");
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw NoGlContext("EGL: no surfaceless display (Mesa's EGL_MESA_platform_surfaceless)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw NoGlContext(egl_error("eglInitialize"));
  if (!eglBindAPI(EGL_OPENGL_API)) throw NoGlContext(egl_error("eglBindAPI(OpenGL)"));
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &configs) || configs == 0)
    config = EGL_NO_CONFIG_KHR;  // surfaceless contexts need no config (EGL_KHR_no_config_context)
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, version.major, EGL_CONTEXT_MINOR_VERSION, version.minor,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT)
    throw NoGlContext(egl_error(("eglCreateContext(OpenGL " + std::to_string(version.major) + "." +
                           std::to_string(version.minor) + " core)").c_str()));
  auto out = std::make_unique<EglContext>(display, ctx);
  out->make_current();
  return out;
}

}  // namespace lfg::render::detail
