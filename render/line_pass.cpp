#include "render/draw_passes.h"

namespace lfg::render {

LinePass::LinePass() : program_("lines.vert.glsl", "lines.frag.glsl", "lines.geom.glsl") {}

void LinePass::upload(const LineLayer& lines) {
  count_ = static_cast<GLsizei>(lines.positions.size() / 2 * 2);
  width_ = lines.width_px;
  if (count_ == 0) return;
  vao_ = make_vertex_array();
  glBindVertexArray(vao_.id());
  positions_ = make_buffer();
  upload_buffer(GL_ARRAY_BUFFER, positions_, lines.positions.data(), count_ * sizeof(Eigen::Vector3f));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  std::vector<Rgba8> colors = lines.colors;
  colors.resize(count_, {255, 255, 255, 255});
  colors_ = make_buffer();
  upload_buffer(GL_ARRAY_BUFFER, colors_, colors.data(), colors.size() * sizeof(Rgba8));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Rgba8), nullptr);
  glBindVertexArray(0);
}

void LinePass::draw(const FrameContext& frame) const {
  if (count_ == 0) return;
  program_.use();
  glUniformMatrix4fv(program_.uniform("u_view_proj"), 1, GL_FALSE, frame.view_proj.data());
  glUniform2f(program_.uniform("u_viewport"), static_cast<float>(frame.camera.width),
              static_cast<float>(frame.camera.height));
  glUniform1f(program_.uniform("u_width"), width_);
  glBindVertexArray(vao_.id());
  glDrawArrays(GL_LINES, 0, count_);
  glBindVertexArray(0);
}

}  // namespace lfg::render
