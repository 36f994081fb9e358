#pragma once
// The renderer: given layers (render/layers.h) and a camera, draws into the bound framebuffer (a window
// or an offscreen one) or returns an image. Order: the sky map over the background, opaque points and lines with depth writes, then frame
// images, then splats sorted far to near, blended "over" with premultiplied alpha and depth-tested
// against the opaque layers, then the overlay lines over all of it. Needs a current GL context (render/gl_context.h).
#include <memory>
#include <opencv2/core.hpp>

#include "render/camera.h"
#include "render/layers.h"

namespace lfg::render {

struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;  // GL window coordinates (origin bottom-left)
};

struct DrawOptions {
  bool clear = true;
  bool wait_for_sort = true;  // false in the viewer: draw with the last order while a new one is sorted
  // A level of detail for splats while the view moves: every k-th splat of the depth order, each
  // sqrt(k) times larger so the picture keeps its coverage. 1 draws them all.
  int splat_stride = 1;
};

class PointPass;
class LinePass;
class ImagePass;
class SkyPass;
class SplatPass;
class Framebuffer;

class Renderer {
 public:
  Renderer();  // compiles the shaders; throws lfg::Error with the compiler log when one fails
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads every layer (replacing what was there); its splats become the static ones, with no
  // dynamic ones. Splats start sorting at the next draw.
  void set_layers(const SceneLayers& layers);
  // Uploads the points, lines, overlay, images, sky and background of LAYERS and keeps the splats already on the GPU
  // (LAYERS.splats is ignored): the viewer's per-time layers over static splats uploaded once.
  void set_layers_keeping_splats(const SceneLayers& layers);
  // Replaces only the dynamic (moving) splats. They are drawn sorted together with the static ones in
  // one far-to-near order, so the two kinds blend correctly whichever is in front.
  void set_dynamic_splats(const std::vector<splat::Gaussian>& splats);

  // Draws with CAMERA (whose width and height should match the viewport) into the bound framebuffer.
  void draw(const Camera& camera, const Viewport& viewport, const DrawOptions& options = {});
  // Draws into an offscreen framebuffer of the camera's size and reads it back as RGBA8 (rows top
  // to bottom). Colours are premultiplied by coverage over the layers' background.
  cv::Mat render_image(const Camera& camera);

  size_t splat_count() const;
  size_t splats_drawn() const;  // by the last draw (splat_count() / its stride)
  size_t point_count() const;
  double last_sort_ms() const;  // duration of the sort behind the last drawn splat order

 private:
  Eigen::Vector4f background_;
  std::unique_ptr<PointPass> points_;
  std::unique_ptr<LinePass> lines_, overlay_;
  std::unique_ptr<ImagePass> images_;
  std::unique_ptr<SkyPass> sky_;
  std::unique_ptr<SplatPass> splats_;
  std::unique_ptr<Framebuffer> target_;
};

}  // namespace lfg::render
