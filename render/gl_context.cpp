#include "render/gl_context.h"

#include <algorithm>
#include <cstdlib>

#include "recon/error.h"
#include "render/gl_api.h"
#include "render/gl_context_backends.h"

namespace lfg::render {
namespace {

// The kind whose GetProcAddress filled the function pointers last (OSMesa and EGL pointers differ:
// each dispatches into its own library).
ContextKind loaded_kind = ContextKind::Auto;

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(null)";
}

}  // namespace

const char* context_kind_name(ContextKind kind) {
  switch (kind) {
    case ContextKind::OSMesa: return "osmesa";
    case ContextKind::Egl: return "egl";
    case ContextKind::Window: return "window";
    case ContextKind::Auto: break;
  }
  return "auto";
}

ContextKind parse_context_kind(const std::string& text) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  for (ContextKind k : {ContextKind::Auto, ContextKind::OSMesa, ContextKind::Egl, ContextKind::Window})
    if (t == context_kind_name(k)) return k;
  throw Error("unknown GL context kind '" + text + "' (expected auto, osmesa, egl or window)");
}

void GlContext::make_current() {
  bind();
  if (loaded_kind != kind_) {
    gl::load_functions([this](const char* name) { return proc_address(name); }, context_kind_name(kind_));
    loaded_kind = kind_;
  }
}

ContextInfo GlContext::info() {
  make_current();
  return {gl_string(GL_VERSION), gl_string(GL_RENDERER), gl_string(GL_VENDOR), gl_string(GL_SHADING_LANGUAGE_VERSION)};
}

std::unique_ptr<GlContext> create_offscreen_context(ContextKind kind, GlVersion version) {
  if (kind == ContextKind::Auto) {
    if (const char* env = std::getenv("LFG_GL"); env && *env) kind = parse_context_kind(env);
  }
  if (kind == ContextKind::OSMesa) return detail::create_osmesa_context(version);
  if (kind == ContextKind::Egl) return detail::create_egl_context(version);
  if (kind == ContextKind::Window) throw Error("an offscreen GL context cannot be a window");
  std::string why;
  try {
    return detail::create_egl_context(version);
  } catch (const Error& e) {  // whatever fails with EGL, OSMesa may still work
    why = e.what();
  }
  try {
    return detail::create_osmesa_context(version);
  } catch (const NoGlContext& e) {
    throw NoGlContext("no offscreen OpenGL context: " + why + "; " + e.what());
  }
}

std::vector<ContextProbe> probe_contexts(GlVersion version) {
  std::vector<ContextProbe> out;
  for (ContextKind kind : {ContextKind::Window, ContextKind::OSMesa, ContextKind::Egl}) {
    ContextProbe probe;
    probe.kind = kind;
    try {
      std::unique_ptr<GlContext> ctx = kind == ContextKind::Window
                                           ? create_window_context("lfg4d doctor", 64, 64, version, false)
                                           : create_offscreen_context(kind, version);
      probe.info = ctx->info();
      probe.ok = true;
    } catch (const Error& e) {
      probe.error = e.what();
    }
    out.push_back(probe);
  }
  return out;
}

}  // namespace lfg::render
