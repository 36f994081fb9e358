#include "render/draw_passes.h"

#include <algorithm>

#include "splat/cpu_rasterizer.h"

namespace lfg::render {
namespace {

// What one splat sends to the GPU: 3 RGBA32F texels of geometry.
struct SplatTexels {
  float position_opacity[4];
  float cov_a[4];  // xx, xy, xz, yy
  float cov_b[4];  // yz, zz, unused, unused
};
static_assert(sizeof(SplatTexels) == 48, "3 RGBA32F texels per splat");

uint8_t to_byte(float v) { return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

}  // namespace

SplatPass::SplatPass() : program_("splats.vert.glsl", "splats.frag.glsl") {}

void SplatPass::upload(const std::vector<splat::Gaussian>& splats) {
  count_ = splats.size();
  uploaded_generation_ = 0;
  last_sort_ms_ = 0;
  std::vector<Eigen::Vector3f> positions(count_);
  std::vector<SplatTexels> texels(count_);
  std::vector<Rgba8> colors(count_);
  for (size_t i = 0; i < count_; ++i) {
    const splat::Gaussian& g = splats[i];
    const Eigen::Matrix3f s = splat::covariance(g);
    positions[i] = g.position;
    texels[i] = {{g.position.x(), g.position.y(), g.position.z(), g.opacity},
                 {s(0, 0), s(0, 1), s(0, 2), s(1, 1)},
                 {s(1, 2), s(2, 2), 0, 0}};
    colors[i] = {to_byte(g.color.x()), to_byte(g.color.y()), to_byte(g.color.z()), 255};
  }
  sorter_.set_positions(std::move(positions));
  if (count_ == 0) return;
  geometry_ = make_buffer();
  upload_buffer(GL_TEXTURE_BUFFER, geometry_, texels.data(), texels.size() * sizeof(SplatTexels));
  geometry_texture_ = make_texture();
  glBindTexture(GL_TEXTURE_BUFFER, geometry_texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, geometry_.id());
  colors_ = make_buffer();
  upload_buffer(GL_TEXTURE_BUFFER, colors_, colors.data(), colors.size() * sizeof(Rgba8));
  color_texture_ = make_texture();
  glBindTexture(GL_TEXTURE_BUFFER, color_texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA8, colors_.id());
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  vao_ = make_vertex_array();
  order_ = make_buffer();
  glBindVertexArray(vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, order_.id());
  glEnableVertexAttribArray(0);
  glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, sizeof(uint32_t), nullptr);
  glVertexAttribDivisor(0, 1);
  glBindVertexArray(0);
  gl::check_error("uploading splats");
}

void SplatPass::draw(const FrameContext& frame, bool wait) {
  if (count_ == 0) return;
  const Eigen::Matrix4f view = frame.camera.world_to_camera();
  sorter_.request(view);
  const auto sorted = wait ? sorter_.wait() : sorter_.latest();
  if (!sorted) return;  // the first order is still being computed
  if (sorted->generation != uploaded_generation_) {
    upload_buffer(GL_ARRAY_BUFFER, order_, sorted->order.data(), sorted->order.size() * sizeof(uint32_t),
                  GL_STREAM_DRAW);
    uploaded_generation_ = sorted->generation;
    last_sort_ms_ = sorted->milliseconds;
  }
  const Camera& cam = frame.camera;
  const Eigen::Matrix4f proj = cam.projection();
  program_.use();
  glUniformMatrix4fv(program_.uniform("u_view"), 1, GL_FALSE, view.data());
  glUniform4f(program_.uniform("u_intrinsics"), cam.intrinsics.fx, cam.intrinsics.fy, cam.intrinsics.cx,
              cam.intrinsics.cy);
  glUniform2f(program_.uniform("u_viewport"), static_cast<float>(cam.width), static_cast<float>(cam.height));
  glUniform2f(program_.uniform("u_depth_map"), proj(2, 2), proj(2, 3));
  glUniform1f(program_.uniform("u_near"), cam.near_plane);
  glUniform1i(program_.uniform("u_geometry"), 0);
  glUniform1i(program_.uniform("u_colors"), 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, geometry_texture_.id());
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, color_texture_.id());
  glBindVertexArray(vao_.id());
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(sorted->order.size()));
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace lfg::render
