#include "render/framebuffer.h"

#include <string>

#include "recon/error.h"

namespace lfg::render {

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw Error("framebuffer size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width > max_size || height > max_size)
    throw Error("framebuffer " + std::to_string(width) + "x" + std::to_string(height) + " exceeds the GL limit " +
                std::to_string(max_size));
  color_ = make_texture();
  glBindTexture(GL_TEXTURE_2D, color_.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  depth_ = Renderbuffer(id);
  glBindRenderbuffer(GL_RENDERBUFFER, id);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &id);
  fbo_ = FramebufferObject(id);
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.id(), 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error("offscreen framebuffer " + std::to_string(width) + "x" + std::to_string(height) + " is incomplete");
  gl::check_error("creating the offscreen framebuffer");
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glViewport(0, 0, width_, height_);
}

void Framebuffer::copy_to(const Framebuffer& target) const {
  if (target.width_ != width_ || target.height_ != height_) throw Error("framebuffer copy: the sizes differ");
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.fbo_.id());
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                    GL_NEAREST);
  target.bind();
}

cv::Mat Framebuffer::read_rgba() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  return read_pixels_rgba(0, 0, width_, height_);
}

cv::Mat read_pixels_rgba(int x, int y, int width, int height) {
  cv::Mat bottom_up(height, width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data);
  gl::check_error("reading pixels back");
  cv::Mat out;
  cv::flip(bottom_up, out, 0);  // GL rows start at the bottom
  return out;
}

}  // namespace lfg::render
