#include "render/draw_passes.h"

#include <opencv2/imgproc.hpp>

namespace lfg::render {
namespace {

constexpr int kMaxImageWidth = 320;  // frustum thumbnails: enough detail, bounded texture memory

}  // namespace

ImagePass::ImagePass() : program_("image.vert.glsl", "image.frag.glsl") {}

void ImagePass::upload(const std::vector<ImageQuad>& images) {
  quads_.clear();
  for (const ImageQuad& q : images) {
    if (q.image.empty() || q.image.type() != CV_8UC3) continue;
    Quad out;
    cv::Mat image = q.image;
    if (image.cols > kMaxImageWidth)
      cv::resize(image, image, cv::Size(kMaxImageWidth, image.rows * kMaxImageWidth / image.cols), 0, 0, cv::INTER_AREA);
    if (!image.isContinuous()) image = image.clone();
    out.texture = make_texture();
    glBindTexture(GL_TEXTURE_2D, out.texture.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.cols, image.rows, 0, GL_RGB, GL_UNSIGNED_BYTE, image.data);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    // Two triangles: position xyz + uv, image row 0 (v = 0) at the top corners.
    const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    std::vector<float> vertices;
    for (int k : order) {
      vertices.insert(vertices.end(), {q.corners[k].x(), q.corners[k].y(), q.corners[k].z(), uv[k][0], uv[k][1]});
    }
    out.vao = make_vertex_array();
    glBindVertexArray(out.vao.id());
    out.vertices = make_buffer();
    upload_buffer(GL_ARRAY_BUFFER, out.vertices, vertices.data(), vertices.size() * sizeof(float));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    out.opacity = q.opacity;
    quads_.push_back(std::move(out));
  }
  glBindVertexArray(0);
}

void ImagePass::draw(const FrameContext& frame) const {
  if (quads_.empty()) return;
  program_.use();
  glUniformMatrix4fv(program_.uniform("u_view_proj"), 1, GL_FALSE, frame.view_proj.data());
  glUniform1i(program_.uniform("u_image"), 0);
  glActiveTexture(GL_TEXTURE0);
  for (const Quad& q : quads_) {
    glUniform1f(program_.uniform("u_opacity"), q.opacity);
    glBindTexture(GL_TEXTURE_2D, q.texture.id());
    glBindVertexArray(q.vao.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
  glBindVertexArray(0);
}

}  // namespace lfg::render
