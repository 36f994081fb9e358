#include "render/draw_passes.h"

namespace lfg::render {

static_assert(sizeof(Eigen::Vector3f) == 12 && sizeof(std::array<uint8_t, 3>) == 3, "tightly packed vertex arrays");

PointPass::PointPass() : program_("points.vert.glsl", "points.frag.glsl") {}

void PointPass::upload(const std::vector<PointLayer>& layers) {
  batches_.clear();
  for (const PointLayer& layer : layers) {
    if (layer.positions.empty()) continue;
    Batch b;
    b.vao = make_vertex_array();
    glBindVertexArray(b.vao.id());
    b.positions = make_buffer();
    upload_buffer(GL_ARRAY_BUFFER, b.positions, layer.positions.data(), layer.positions.size() * 12);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    b.colors = make_buffer();
    std::vector<std::array<uint8_t, 3>> colors = layer.colors;
    colors.resize(layer.positions.size(), {255, 255, 255});
    upload_buffer(GL_ARRAY_BUFFER, b.colors, colors.data(), colors.size() * 3);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, 3, nullptr);
    b.count = static_cast<GLsizei>(layer.positions.size());
    b.size = layer.point_size_px;
    batches_.push_back(std::move(b));
  }
  glBindVertexArray(0);
}

size_t PointPass::count() const {
  size_t n = 0;
  for (const auto& b : batches_) n += b.count;
  return n;
}

void PointPass::draw(const FrameContext& frame) const {
  if (batches_.empty()) return;
  program_.use();
  glUniformMatrix4fv(program_.uniform("u_view_proj"), 1, GL_FALSE, frame.view_proj.data());
  glEnable(GL_PROGRAM_POINT_SIZE);
  for (const Batch& b : batches_) {
    glUniform1f(program_.uniform("u_point_size"), b.size);
    glUniform1i(program_.uniform("u_round"), b.size >= 3);
    glBindVertexArray(b.vao.id());
    glDrawArrays(GL_POINTS, 0, b.count);
  }
  glBindVertexArray(0);
}

}  // namespace lfg::render
