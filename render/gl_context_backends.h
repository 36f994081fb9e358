#pragma once
// Factories of the platform contexts, one file each (gl_context_osmesa.cpp, gl_context_egl.cpp,
// gl_context_glfw.cpp). Internal to render/: use create_offscreen_context / create_window_context.
#include <memory>

#include "render/gl_context.h"

namespace lfg::render::detail {

std::unique_ptr<GlContext> create_osmesa_context(GlVersion version);
std::unique_ptr<GlContext> create_egl_context(GlVersion version);

}  // namespace lfg::render::detail
