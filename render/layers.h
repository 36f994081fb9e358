#pragma once
// What the renderer draws: plain data, no GL. The app and the viewer fill these (render/scene_layers.h
// converts a fused Scene4D); the renderer never looks at where they came from.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::render {

using Rgba8 = std::array<uint8_t, 4>;

// Round screen-space points of a fixed pixel size.
struct PointLayer {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<uint8_t, 3>> colors;  // RGB, one per position
  float point_size_px = 2;
  bool in_locality_order = false;  // already in render::locality_order (the pass then skips reordering)
};

// Line segments (pairs of vertices) of a fixed pixel width: frustums, trajectories, grid, boxes, trails.
struct LineLayer {
  std::vector<Eigen::Vector3f> positions;  // 2 per segment
  std::vector<Rgba8> colors;               // one per vertex
  float width_px = 1.5f;

  void add_segment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Rgba8& color);
  void add_polyline(const std::vector<Eigen::Vector3f>& points, const Rgba8& color);
};

// An image drawn on a world-space quad (a frustum's frame image).
struct ImageQuad {
  std::array<Eigen::Vector3f, 4> corners;  // top-left, top-right, bottom-right, bottom-left of the image
  cv::Mat image;                            // CV_8UC3 RGB
  float opacity = 0.85f;
};

struct SceneLayers {
  std::vector<PointLayer> points;
  std::vector<splat::Gaussian> splats;
  LineLayer lines;
  // Drawn last, over everything (no depth test): annotations that must not hide in the scene, such as
  // the viewer's rulers, which lie on the road its points or splats also cover.
  LineLayer overlay;
  std::vector<ImageQuad> images;
  // The sky behind everything, over the background: the scene's sky map (Scene4D::sky; CV_8UC4
  // equirectangular, recon/fusion/sky_map.h); empty for none.
  cv::Mat sky;
  Eigen::Vector4f background{0.08f, 0.08f, 0.1f, 1.0f};  // straight RGBA in [0,1]
};

}  // namespace lfg::render
