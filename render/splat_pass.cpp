#include "render/draw_passes.h"

#include <algorithm>
#include <cmath>

#include "splat/cpu_rasterizer.h"

namespace lfg::render {
namespace {

// What one splat sends to the GPU: 3 RGBA32F texels of geometry and one RGBA8 colour.
struct SplatTexels {
  float position_opacity[4];
  float cov_a[4];  // xx, xy, xz, yy
  float cov_b[4];  // yz, zz, unused, unused
};
static_assert(sizeof(SplatTexels) == 48, "3 RGBA32F texels per splat");

uint8_t to_byte(float v) { return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

struct SplatData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<SplatTexels> texels;
  std::vector<Rgba8> colors;
};

SplatData pack(const std::vector<splat::Gaussian>& splats) {
  SplatData d;
  d.positions.resize(splats.size());
  d.texels.resize(splats.size());
  d.colors.resize(splats.size());
  for (size_t i = 0; i < splats.size(); ++i) {
    const splat::Gaussian& g = splats[i];
    const Eigen::Matrix3f s = splat::covariance(g);
    d.positions[i] = g.position;
    d.texels[i] = {{g.position.x(), g.position.y(), g.position.z(), g.opacity},
                   {s(0, 0), s(0, 1), s(0, 2), s(1, 1)},
                   {s(1, 2), s(2, 2), 0, 0}};
    d.colors[i] = {to_byte(g.color.x()), to_byte(g.color.y()), to_byte(g.color.z()), 255};
  }
  return d;
}

// A new buffer of BYTES holding the first KEEP bytes of OLD (when there is one).
Buffer grown_buffer(const Buffer& old, size_t bytes, size_t keep) {
  Buffer grown = make_buffer();
  upload_buffer(GL_COPY_WRITE_BUFFER, grown, nullptr, bytes, GL_DYNAMIC_DRAW);
  if (old && keep > 0) {
    glBindBuffer(GL_COPY_READ_BUFFER, old.id());
    glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, static_cast<GLsizeiptr>(keep));
  }
  return grown;
}

}  // namespace

SplatPass::SplatPass() : program_("splats.vert.glsl", "splats.frag.glsl", "splats.geom.glsl") {
  vao_ = make_vertex_array();
  order_ = make_buffer();
  glBindVertexArray(vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, order_.id());
  glEnableVertexAttribArray(0);
  glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, sizeof(uint32_t), nullptr);
  glBindVertexArray(0);
}

void SplatPass::reserve(size_t count, size_t keep) {
  if (count <= capacity_) return;
  // Room for the moving splats to grow a little without copying the static ones again.
  capacity_ = count + count / 8;
  geometry_ = grown_buffer(geometry_, capacity_ * sizeof(SplatTexels), keep * sizeof(SplatTexels));
  colors_ = grown_buffer(colors_, capacity_ * sizeof(Rgba8), keep * sizeof(Rgba8));
  geometry_texture_ = make_texture();
  glBindTexture(GL_TEXTURE_BUFFER, geometry_texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, geometry_.id());
  color_texture_ = make_texture();
  glBindTexture(GL_TEXTURE_BUFFER, color_texture_.id());
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA8, colors_.id());
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

void SplatPass::upload(const std::vector<splat::Gaussian>& splats) {
  SplatData d = pack(splats);
  static_count_ = splats.size();
  dynamic_count_ = 0;
  uploaded_generation_ = 0;
  uploaded_order_size_ = 0;
  last_sort_ms_ = 0;
  sorter_.set_positions(std::move(d.positions));
  // Exactly the static splats: a scene without moving ones wastes no memory.
  capacity_ = 0;
  geometry_.reset();
  colors_.reset();
  if (static_count_ == 0) return;
  reserve(static_count_, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, geometry_.id());
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_count_ * sizeof(SplatTexels), d.texels.data());
  glBindBuffer(GL_TEXTURE_BUFFER, colors_.id());
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_count_ * sizeof(Rgba8), d.colors.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  gl::check_error("uploading splats");
}

void SplatPass::upload_dynamic(const std::vector<splat::Gaussian>& splats) {
  SplatData d = pack(splats);
  dynamic_count_ = splats.size();
  sorter_.set_dynamic_positions(std::move(d.positions));
  if (dynamic_count_ == 0) return;
  reserve(static_count_ + dynamic_count_, static_count_);
  glBindBuffer(GL_TEXTURE_BUFFER, geometry_.id());
  glBufferSubData(GL_TEXTURE_BUFFER, static_count_ * sizeof(SplatTexels), dynamic_count_ * sizeof(SplatTexels),
                  d.texels.data());
  glBindBuffer(GL_TEXTURE_BUFFER, colors_.id());
  glBufferSubData(GL_TEXTURE_BUFFER, static_count_ * sizeof(Rgba8), dynamic_count_ * sizeof(Rgba8), d.colors.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  gl::check_error("uploading moving splats");
}

void SplatPass::draw(const FrameContext& frame, bool wait, int stride) {
  drawn_ = 0;
  if (count() == 0) return;
  const Eigen::Matrix4f view = frame.camera.world_to_camera();
  sorter_.request(view);
  const auto sorted = wait ? sorter_.wait() : sorter_.latest();
  if (!sorted) return;  // the first order is still being computed
  if (sorted->generation != uploaded_generation_) {
    const size_t bytes = sorted->order.size() * sizeof(uint32_t);
    if (sorted->order.size() == uploaded_order_size_ && bytes > 0) {  // same size: rewrite, no new storage
      glBindBuffer(GL_ARRAY_BUFFER, order_.id());
      glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), sorted->order.data());
    } else {
      upload_buffer(GL_ARRAY_BUFFER, order_, sorted->order.data(), bytes, GL_STREAM_DRAW);
    }
    uploaded_generation_ = sorted->generation;
    uploaded_order_size_ = sorted->order.size();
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
  glUniform1i(program_.uniform("u_count"), static_cast<GLint>(count()));
  stride = std::max(1, stride);
  glUniform1f(program_.uniform("u_lod_scale"), std::sqrt(static_cast<float>(stride)));
  glUniform1i(program_.uniform("u_geometry"), 0);
  glUniform1i(program_.uniform("u_colors"), 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, geometry_texture_.id());
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, color_texture_.id());
  glBindVertexArray(vao_.id());
  // Every stride-th index of the order: the attribute steps over the others.
  glBindBuffer(GL_ARRAY_BUFFER, order_.id());
  glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, static_cast<GLsizei>(stride * sizeof(uint32_t)), nullptr);
  drawn_ = (uploaded_order_size_ + stride - 1) / stride;
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(drawn_));
  glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, sizeof(uint32_t), nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace lfg::render
