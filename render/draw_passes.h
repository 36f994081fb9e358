#pragma once
// The renderer's passes, one per kind of layer. Each owns its GL program and buffers: upload() sends
// data, draw() issues the calls for one camera. Internal to render/ (use Renderer).
#include <memory>
#include <vector>

#include "render/camera.h"
#include "render/gl_objects.h"
#include "render/layers.h"
#include "render/splat_sort.h"

namespace lfg::render {

struct FrameContext {
  Camera camera;
  Eigen::Matrix4f view_proj;
};

class PointPass {
 public:
  PointPass();
  void upload(const std::vector<PointLayer>& layers);
  void draw(const FrameContext& frame) const;
  size_t count() const;

 private:
  struct Batch {
    VertexArray vao;
    Buffer positions, colors;
    GLsizei count = 0;
    float size = 2;
  };
  Program program_;
  std::vector<Batch> batches_;
};

class LinePass {
 public:
  LinePass();
  void upload(const LineLayer& lines);
  void draw(const FrameContext& frame) const;

 private:
  Program program_;
  VertexArray vao_;
  Buffer positions_, colors_;
  GLsizei count_ = 0;
  float width_ = 1.5f;
};

class ImagePass {
 public:
  ImagePass();
  void upload(const std::vector<ImageQuad>& images);
  void draw(const FrameContext& frame) const;

 private:
  struct Quad {
    VertexArray vao;
    Buffer vertices;
    Texture texture;
    float opacity = 1;
  };
  Program program_;
  std::vector<Quad> quads_;
};

// The sky map (SceneLayers::sky) behind everything: one triangle over the viewport, each fragment's
// world direction looked up in the equirectangular map.
class SkyPass {
 public:
  SkyPass();
  // Replaces the map (an empty one draws nothing); the texture stays when SKY is the map uploaded last.
  void upload(const cv::Mat& sky);
  // ORIGIN: the viewport's lower-left corner in window coordinates (fragments find their pixel from it).
  void draw(const FrameContext& frame, const Eigen::Vector2f& origin) const;

 private:
  Program program_;
  VertexArray vao_;  // empty: the shader makes the triangle's corners
  Texture texture_;
  cv::Mat uploaded_;
};

class SplatPass {
 public:
  SplatPass();
  // Replaces every splat: SPLATS become the static ones (kept on the GPU), with no dynamic ones.
  void upload(const std::vector<splat::Gaussian>& splats);
  // Replaces only the dynamic splats, stored after the static ones and sorted together with them.
  void upload_dynamic(const std::vector<splat::Gaussian>& splats);
  // Asks the sorter for this view; draws with the newest finished order (waiting for this view's
  // order first when WAIT is set, as headless renders must), every STRIDE-th splat of it.
  void draw(const FrameContext& frame, bool wait, int stride = 1);
  size_t count() const { return static_count_ + dynamic_count_; }
  size_t drawn() const { return drawn_; }
  double last_sort_ms() const { return last_sort_ms_; }

 private:
  // Makes room for COUNT splats, keeping the first KEEP (the static ones) already on the GPU.
  void reserve(size_t count, size_t keep);

  Program program_;
  VertexArray vao_;
  Buffer geometry_, colors_, order_;
  Texture geometry_texture_, color_texture_;
  size_t static_count_ = 0, dynamic_count_ = 0, capacity_ = 0;
  SplatSorter sorter_;
  uint64_t uploaded_generation_ = 0;
  size_t uploaded_order_size_ = 0, drawn_ = 0;
  double last_sort_ms_ = 0;
};

}  // namespace lfg::render
