#pragma once
// Owning handles of GL objects (deleted with their owner; the context must be current) and shader
// programs built from the GLSL sources embedded from shaders/.
#include <string>
#include <utility>

#include "render/gl_api.h"

namespace lfg::render {

// A GL name with its deleter; movable, not copyable.
template <void (*Delete)(GLuint)>
class GlHandle {
 public:
  GlHandle() = default;
  explicit GlHandle(GLuint id) : id_(id) {}
  ~GlHandle() { reset(); }
  GlHandle(GlHandle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlHandle& operator=(GlHandle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

namespace detail {
inline void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
inline void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void delete_program(GLuint id) { glDeleteProgram(id); }
}  // namespace detail

using Buffer = GlHandle<detail::delete_buffer>;
using VertexArray = GlHandle<detail::delete_vertex_array>;
using Texture = GlHandle<detail::delete_texture>;
using FramebufferObject = GlHandle<detail::delete_framebuffer>;
using Renderbuffer = GlHandle<detail::delete_renderbuffer>;
using ProgramObject = GlHandle<detail::delete_program>;

Buffer make_buffer();
VertexArray make_vertex_array();
Texture make_texture();

// Uploads BYTES to BUFFER bound at TARGET (GL_ARRAY_BUFFER, GL_TEXTURE_BUFFER ...), replacing its storage.
void upload_buffer(GLenum target, const Buffer& buffer, const void* data, size_t bytes, GLenum usage = GL_STATIC_DRAW);

// A linked program from embedded shaders (names of files in shaders/, e.g. "points.vert.glsl").
// Throws lfg::Error with the compiler log on failure.
class Program {
 public:
  Program() = default;
  Program(const std::string& vertex, const std::string& fragment, const std::string& geometry = "");
  void use() const { glUseProgram(program_.id()); }
  GLint uniform(const char* name) const { return glGetUniformLocation(program_.id(), name); }
  explicit operator bool() const { return static_cast<bool>(program_); }

 private:
  ProgramObject program_;
};

}  // namespace lfg::render
