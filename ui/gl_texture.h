#pragma once
// An RGB image as a GL texture the UI can show (ImGui::Image). The GL context must be current.
#include <opencv2/core.hpp>

#include "render/gl_objects.h"

namespace lfg::ui {

class ImageTexture {
 public:
  void upload(const cv::Mat& rgb);  // CV_8UC3; replaces the texture's contents (and size)
  unsigned id() const { return texture_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return !texture_ || width_ == 0; }

 private:
  render::Texture texture_;
  int width_ = 0, height_ = 0;
};

}  // namespace lfg::ui
