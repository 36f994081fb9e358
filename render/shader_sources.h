#pragma once
// GLSL sources of shaders/*.glsl, embedded into the library at build time (render/CMakeLists.txt runs
// shaders/embed_shaders.cmake), so the binary does not need the source tree.
#include <string_view>

namespace lfg::render {

// The source of shaders/NAME (e.g. "splats.vert.glsl"); throws lfg::Error for an unknown name.
std::string_view shader_source(std::string_view name);

}  // namespace lfg::render
