#pragma once
// An offscreen render target (RGBA8 colour, 24-bit depth) and its read-back to an image.
#include <opencv2/core.hpp>

#include "render/gl_objects.h"

namespace lfg::render {

class Framebuffer {
 public:
  Framebuffer(int width, int height);  // the GL context must be current; throws lfg::Error when incomplete
  int width() const { return width_; }
  int height() const { return height_; }
  void bind() const;  // as the draw and read target, with the viewport set to the whole image
  // The colour attachment as RGBA8 (CV_8UC4, R first), rows top to bottom.
  cv::Mat read_rgba() const;
  GLuint color_texture() const { return color_.id(); }
  // Copies colour and depth into TARGET (of the same size), leaving TARGET bound.
  void copy_to(const Framebuffer& target) const;

 private:
  int width_, height_;
  FramebufferObject fbo_;
  Texture color_;
  Renderbuffer depth_;
};

// Reads the currently bound read framebuffer's rectangle as RGBA8, rows top to bottom.
cv::Mat read_pixels_rgba(int x, int y, int width, int height);

}  // namespace lfg::render
