// OSMesa: Mesa's software rasteriser (llvmpipe) with no display. Rendering goes to framebuffer objects,
// so the context's own buffer is a token 16x16 one. (osmesa.h includes <GL/gl.h>: keep gl_api.h out of
// this file.)
#include <GL/osmesa.h>

#include <string>
#include <vector>

#include "recon/error.h"
#include "render/gl_context_backends.h"

namespace lfg::render::detail {
namespace {

class OsmesaContext : public GlContext {
 public:
  explicit OsmesaContext(OSMesaContext ctx) : GlContext(ContextKind::OSMesa), ctx_(ctx), buffer_(16 * 16 * 4) {}
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }

 private:
  void bind() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw Error("OSMesa: OSMesaMakeCurrent failed");
  }
  void* proc_address(const char* name) override { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

  OSMesaContext ctx_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(GlVersion version) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, version.major, OSMESA_CONTEXT_MINOR_VERSION, version.minor, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx)
    throw NoGlContext("OSMesa: no OpenGL " + std::to_string(version.major) + "." + std::to_string(version.minor) +
                " core context (llvmpipe offers up to 4.5)");
  auto out = std::make_unique<OsmesaContext>(ctx);
  out->make_current();
  return out;
}

}  // namespace lfg::render::detail
