# Writes OUTPUT, a C++ file holding every GLSL file given in SOURCES (|-separated) as a raw string literal,
# looked up by file name through lfg::render::detail::embedded_shader_source() (render/shader_sources.h).
# Run with cmake -P at build time.
set(body "")
string(REPLACE "|" ";" SOURCES "${SOURCES}")  # passed |-separated: a ;-list would split the argument
foreach(path ${SOURCES})
  get_filename_component(name ${path} NAME)
  file(READ ${path} text)
  string(FIND "${text}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${path}: contains the raw-string delimiter )glsl\"")
  endif()
  string(APPEND body "    {\"${name}\", R\"glsl(${text})glsl\"},\n")
endforeach()
file(WRITE ${OUTPUT}.tmp "// Generated from shaders/*.glsl by shaders/embed_shaders.cmake; do not edit.
#include \"render/shader_sources.h\"

#include <map>
#include <string>

#include \"recon/error.h\"

namespace lfg::render::detail {

std::string_view embedded_shader_source(std::string_view name) {
  static const std::map<std::string_view, std::string_view> sources = {
${body}  };
  const auto it = sources.find(name);
  if (it == sources.end()) throw Error(\"no embedded shader named \" + std::string(name));
  return it->second;
}

}  // namespace lfg::render::detail
")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
