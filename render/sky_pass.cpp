#include "render/draw_passes.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace lfg::render {

SkyPass::SkyPass() : program_("sky.vert.glsl", "sky.frag.glsl"), vao_(make_vertex_array()) {}

void SkyPass::upload(const cv::Mat& sky) {
  // The viewer hands the same map over at every change of time: the texture stays.
  if (sky.data == uploaded_.data && sky.size() == uploaded_.size()) return;
  uploaded_ = sky;
  if (sky.empty() || sky.type() != CV_8UC4) {
    texture_ = Texture();
    return;
  }
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  cv::Mat map = sky;
  if (max_size > 0 && map.cols > max_size)
    cv::resize(map, map, cv::Size(max_size, std::max(1, map.rows * max_size / map.cols)), 0, 0, cv::INTER_AREA);
  if (!map.isContinuous()) map = map.clone();
  texture_ = make_texture();
  glBindTexture(GL_TEXTURE_2D, texture_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, map.cols, map.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, map.data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);  // azimuth goes round
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void SkyPass::draw(const FrameContext& frame, const Eigen::Vector2f& origin) const {
  if (!texture_) return;
  const Camera& c = frame.camera;
  const Eigen::Matrix3f ray = c.cam_to_world.topLeftCorner<3, 3>() * c.intrinsics.matrix().inverse();
  program_.use();
  glUniformMatrix3fv(program_.uniform("u_ray"), 1, GL_FALSE, ray.data());
  glUniform2f(program_.uniform("u_origin"), origin.x(), origin.y());
  glUniform1f(program_.uniform("u_height"), static_cast<float>(c.height));
  glUniform1i(program_.uniform("u_sky"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_.id());
  glBindVertexArray(vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

}  // namespace lfg::render
