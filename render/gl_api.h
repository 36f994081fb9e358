#pragma once
// The one OpenGL loader of lfg4d. Every GL call in the renderer (and in the ImGui OpenGL3 backend, built
// with IMGUI_IMPL_OPENGL_LOADER_CUSTOM after including this header) goes through function pointers
// resolved from the current context's own GetProcAddress (OSMesa, EGL or GLFW). Linking against
// libGL/libOpenGL for prototypes would bind calls to the wrong dispatch table under OSMesa.
//
// The pointers live in namespace lfg::gl under the GL names and are brought to global scope with
// using-declarations, so code reads like plain GL. Never include <GL/gl.h> in the same file (GLFW users:
// define GLFW_INCLUDE_NONE).
#include <GL/glcorearb.h>

#include <functional>

#define LFG_GL(type, name) \
  namespace lfg::gl {      \
  extern type name;        \
  }                        \
  using lfg::gl::name;
#include "render/gl_functions.inc"
#undef LFG_GL

namespace lfg::gl {

using ProcLoader = std::function<void*(const char* name)>;

// Resolves every function of gl_functions.inc through LOADER; throws lfg::Error naming the functions
// the context does not provide. SOURCE names the context kind for the message.
void load_functions(const ProcLoader& loader, const char* source);

// Throws lfg::Error "WHAT: GL error 0x...." when glGetError reports one (clears all pending errors).
void check_error(const char* what);

}  // namespace lfg::gl
