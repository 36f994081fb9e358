#include "render/gl_api.h"

#include <sstream>
#include <string>

#include "recon/error.h"

#define LFG_GL(type, name) type lfg::gl::name = nullptr;
#include "render/gl_functions.inc"
#undef LFG_GL

namespace lfg::gl {

void load_functions(const ProcLoader& loader, const char* source) {
  std::string missing;
#define LFG_GL(type, name)                                  \
  name = reinterpret_cast<type>(loader(#name));             \
  if (!name) missing += std::string(missing.empty() ? "" : ", ") + #name;
#include "render/gl_functions.inc"
#undef LFG_GL
  if (!missing.empty()) throw Error(std::string(source) + ": OpenGL functions missing: " + missing);
}

void check_error(const char* what) {
  GLenum first = GL_NO_ERROR;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError())
    if (first == GL_NO_ERROR) first = e;
  if (first != GL_NO_ERROR) {
    std::ostringstream msg;
    msg << what << ": GL error 0x" << std::hex << first;
    throw Error(msg.str());
  }
}

}  // namespace lfg::gl
