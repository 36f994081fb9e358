#include "render/renderer.h"

#include "recon/error.h"
#include "render/draw_passes.h"
#include "render/framebuffer.h"

namespace lfg::render {

Renderer::Renderer()
    : background_(0, 0, 0, 1),
      points_(std::make_unique<PointPass>()),
      lines_(std::make_unique<LinePass>()),
      overlay_(std::make_unique<LinePass>()),
      images_(std::make_unique<ImagePass>()),
      sky_(std::make_unique<SkyPass>()),
      splats_(std::make_unique<SplatPass>()) {}

Renderer::~Renderer() = default;

void Renderer::set_layers(const SceneLayers& layers) {
  set_layers_keeping_splats(layers);
  splats_->upload(layers.splats);
}

void Renderer::set_layers_keeping_splats(const SceneLayers& layers) {
  background_ = layers.background;
  points_->upload(layers.points);
  lines_->upload(layers.lines);
  overlay_->upload(layers.overlay);
  images_->upload(layers.images);
  sky_->upload(layers.sky);
  gl::check_error("uploading layers");
}

void Renderer::set_dynamic_splats(const std::vector<splat::Gaussian>& splats) { splats_->upload_dynamic(splats); }

void Renderer::draw(const Camera& camera, const Viewport& viewport, const DrawOptions& options) {
  if (camera.width <= 0 || camera.height <= 0 || !camera.intrinsics.valid())
    throw Error("render: the camera needs a size and valid intrinsics");
  const FrameContext frame{camera, camera.view_projection()};
  glViewport(viewport.x, viewport.y, viewport.width, viewport.height);
  if (options.clear) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(viewport.x, viewport.y, viewport.width, viewport.height);
    const float a = background_[3];
    glClearColor(background_[0] * a, background_[1] * a, background_[2] * a, a);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
  }
  glDisable(GL_CULL_FACE);
  // Blending is premultiplied colour "over" what is there: the sky over the background, then (after
  // the opaque points) everything else over both. The sky writes no depth: it is at infinity.
  glBlendEquation(GL_FUNC_ADD);
  glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  sky_->draw(frame, Eigen::Vector2f(static_cast<float>(viewport.x), static_cast<float>(viewport.y)));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  points_->draw(frame);
  glEnable(GL_BLEND);
  lines_->draw(frame);
  images_->draw(frame);
  glDepthMask(GL_FALSE);  // splats are tested against opaque layers but never occlude each other by depth
  splats_->draw(frame, options.wait_for_sort, options.splat_stride);
  glDepthMask(GL_TRUE);
  glDisable(GL_DEPTH_TEST);
  overlay_->draw(frame);
  glDisable(GL_BLEND);
  gl::check_error("drawing");
}

cv::Mat Renderer::render_image(const Camera& camera) {
  if (!target_ || target_->width() != camera.width || target_->height() != camera.height)
    target_ = std::make_unique<Framebuffer>(camera.width, camera.height);
  target_->bind();
  draw(camera, {0, 0, camera.width, camera.height});
  return target_->read_rgba();
}

size_t Renderer::splat_count() const { return splats_->count(); }
size_t Renderer::splats_drawn() const { return splats_->drawn(); }
size_t Renderer::point_count() const { return points_->count(); }
double Renderer::last_sort_ms() const { return splats_->last_sort_ms(); }

}  // namespace lfg::render
