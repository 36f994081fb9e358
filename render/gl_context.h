#pragma once
// OpenGL contexts: OSMesa (software, offscreen; what the tests use), EGL surfaceless (offscreen, a GPU
// when there is one) and a GLFW window (the viewer). All of them load the same GL functions through
// render/gl_api.h when made current. Creating one never crashes when GL is missing: it throws NoGlContext.
#include <memory>
#include <string>
#include <vector>

#include "recon/error.h"

struct GLFWwindow;

namespace lfg::render {

enum class ContextKind { Auto, OSMesa, Egl, Window };

// This machine cannot give the context asked for (no driver, no display, the version refused): what the
// GL tests skip on. Anything else that goes wrong once a context exists (a GL function missing from the
// loaded library, a shader that does not compile) is a plain lfg::Error: a bug, never a skip.
class NoGlContext : public Error {
 public:
  using Error::Error;
};
const char* context_kind_name(ContextKind kind);
// "osmesa", "egl", "window" or "auto" (case-insensitive); throws lfg::Error on anything else.
ContextKind parse_context_kind(const std::string& text);

struct GlVersion {
  int major = 3, minor = 3;  // core profile; llvmpipe offers up to 4.5
};

// What glGetString reports for a current context.
struct ContextInfo {
  std::string version, renderer, vendor, glsl;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  ContextKind kind() const { return kind_; }
  // Makes the context current on this thread and (re)loads the GL functions when another kind of
  // context loaded them last.
  void make_current();
  ContextInfo info();  // makes the context current first

 protected:
  explicit GlContext(ContextKind kind) : kind_(kind) {}
  virtual void bind() = 0;                              // the platform's make-current
  virtual void* proc_address(const char* name) = 0;     // the platform's GetProcAddress

 private:
  ContextKind kind_;
};

// A window with a GL context (GLFW). Needs a display; throws NoGlContext when there is none.
class WindowContext : public GlContext {
 public:
  ~WindowContext() override;
  GLFWwindow* window() const { return window_; }
  void swap_buffers();
  bool should_close() const;
  void framebuffer_size(int* width, int* height) const;

 private:
  friend std::unique_ptr<WindowContext> create_window_context(const std::string&, int, int, GlVersion, bool);
  WindowContext(GLFWwindow* window);
  void bind() override;
  void* proc_address(const char* name) override;
  GLFWwindow* window_;
};

// An offscreen context of KIND. Auto tries LFG_GL from the environment ("osmesa" or "egl") when set,
// else EGL surfaceless then OSMesa. Throws NoGlContext listing why each kind failed.
std::unique_ptr<GlContext> create_offscreen_context(ContextKind kind = ContextKind::Auto, GlVersion version = {});
std::unique_ptr<WindowContext> create_window_context(const std::string& title, int width, int height,
                                                     GlVersion version = {}, bool visible = true);

// For `lfg4d doctor`: tries each kind of context and reports what it gives or why it failed.
struct ContextProbe {
  ContextKind kind;
  bool ok = false;
  ContextInfo info;
  std::string error;
};
std::vector<ContextProbe> probe_contexts(GlVersion version = {});

}  // namespace lfg::render
