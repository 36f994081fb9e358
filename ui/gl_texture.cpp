#include "ui/gl_texture.h"

namespace lfg::ui {

void ImageTexture::upload(const cv::Mat& rgb) {
  if (!texture_) texture_ = render::make_texture();
  const cv::Mat packed = rgb.isContinuous() ? rgb : rgb.clone();
  glBindTexture(GL_TEXTURE_2D, texture_.id());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, packed.cols, packed.rows, 0, GL_RGB, GL_UNSIGNED_BYTE, packed.data);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  width_ = packed.cols;
  height_ = packed.rows;
}

}  // namespace lfg::ui
