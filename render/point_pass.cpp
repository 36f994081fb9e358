#include "render/draw_passes.h"
#include "render/point_order.h"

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
    // Drawn in Z-order (render/point_order.h): the same image, several times faster on llvmpipe.
    PointLayer ordered;
    if (!layer.in_locality_order) {
      ordered = layer;
      order_for_locality(ordered);
    }
    const PointLayer& l = layer.in_locality_order ? layer : ordered;
    std::vector<std::array<uint8_t, 3>> padded;
    const std::array<uint8_t, 3>* colors = l.colors.data();
    if (l.colors.size() < l.positions.size()) {
      padded = l.colors;
      padded.resize(l.positions.size(), {255, 255, 255});
      colors = padded.data();
    }
    b.positions = make_buffer();
    upload_buffer(GL_ARRAY_BUFFER, b.positions, l.positions.data(), l.positions.size() * 12);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    b.colors = make_buffer();
    upload_buffer(GL_ARRAY_BUFFER, b.colors, colors, l.positions.size() * 3);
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
  glDisable(GL_PROGRAM_POINT_SIZE);
  for (const Batch& b : batches_) {
    glPointSize(b.size);
    glUniform1i(program_.uniform("u_round"), b.size >= 3);
    glBindVertexArray(b.vao.id());
    glDrawArrays(GL_POINTS, 0, b.count);
  }
  glBindVertexArray(0);
}

}  // namespace lfg::render
