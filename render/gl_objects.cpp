#include "render/gl_objects.h"

#include <vector>

#include "recon/error.h"
#include "render/shader_sources.h"

namespace lfg::render {
namespace {

GLuint compile(GLenum type, const std::string& name) {
  const std::string_view source = shader_source(name);
  const GLchar* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint size = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &size);
    std::vector<char> log(std::max(size, 1));
    glGetShaderInfoLog(shader, size, nullptr, log.data());
    glDeleteShader(shader);
    throw Error("shaders/" + name + ": does not compile: " + std::string(log.data()));
  }
  return shader;
}

}  // namespace

Buffer make_buffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return Buffer(id);
}

VertexArray make_vertex_array() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return VertexArray(id);
}

Texture make_texture() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return Texture(id);
}

void upload_buffer(GLenum target, const Buffer& buffer, const void* data, size_t bytes, GLenum usage) {
  glBindBuffer(target, buffer.id());
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
}

Program::Program(const std::string& vertex, const std::string& fragment, const std::string& geometry) {
  std::vector<GLuint> shaders = {compile(GL_VERTEX_SHADER, vertex), compile(GL_FRAGMENT_SHADER, fragment)};
  if (!geometry.empty()) shaders.push_back(compile(GL_GEOMETRY_SHADER, geometry));
  program_ = ProgramObject(glCreateProgram());
  for (GLuint s : shaders) glAttachShader(program_.id(), s);
  glLinkProgram(program_.id());
  for (GLuint s : shaders) {
    glDetachShader(program_.id(), s);
    glDeleteShader(s);
  }
  GLint ok = 0;
  glGetProgramiv(program_.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint size = 0;
    glGetProgramiv(program_.id(), GL_INFO_LOG_LENGTH, &size);
    std::vector<char> log(std::max(size, 1));
    glGetProgramInfoLog(program_.id(), size, nullptr, log.data());
    throw Error("shaders/" + vertex + " + " + fragment + ": do not link: " + std::string(log.data()));
  }
}

}  // namespace lfg::render
