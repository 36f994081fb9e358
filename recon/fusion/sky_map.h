#pragma once
// The sky behind a fused scene: an equirectangular map of world directions, filled from the observed
// frames' sky pixels. Fusion drops sky pixels from its clouds (their depth is the model's guess at
// infinity), which left a hole where a third of a street frame is; but the sky is at infinity, so a
// direction's colour is the same from wherever the camera stands, and one map drawn behind everything
// gives each view its sky, a held-out frame's included (its neighbours saw the same directions).
//
// Map convention (Scene4D::sky): CV_8UC4 RGBA, width 2 x height. A world direction d (OpenCV axes of
// the first camera: x right, y down, z forward) has azimuth atan2(d.x, d.z), 0 straight ahead of the
// first camera, and elevation asin(-d.y); column (azimuth + 180 deg) / 360 deg x width, row
// (90 deg - elevation) / 180 deg x height (row 0 looks straight up), premultiplied alpha. A texel frames
// saw as sky is the mean colour of the sky pixels that fell in it, alpha 255; above a column's seen sky,
// and in its gaps, texels take the nearest seen colour above them (up to the zenith); the map's edge
// fades to alpha 0 over kFeatherTexels; all other texels are all zero.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "recon/prediction.h"

namespace lfg::fusion {

// Texel (column, row; fractional, pixel centres at +0.5) of world direction D in a WIDTH x HEIGHT map.
Eigen::Vector2d sky_texel(const Eigen::Vector3d& d, int width, int height);

class SkyMapBuilder {
 public:
  // The map's width: half the frames' angular resolution (a texel spans about two frame pixels each
  // way, so every texel inside a frame's sky catches some of its pixels and the map has no pinholes),
  // at most kMaxWidth.
  static constexpr int kMaxWidth = 2048;
  static constexpr float kFeatherTexels = 1.5f;
  explicit SkyMapBuilder(const Intrinsics& frame_intrinsics);

  // Adds the sky pixels of one W x H frame: IMAGE RGB (3 per pixel), LABELS the semantic argmax per
  // pixel, its camera (CAM_TO_WORLD, rigid, and INTRINSICS). The sky mask is eroded by a pixel first,
  // so the segmenter's uncertain edge (treetops, wires, roofs against the sky) stays out of the map.
  void add(const uint8_t* image, const uint8_t* labels, int width, int height, const Intrinsics& intrinsics,
           const Eigen::Matrix4f& cam_to_world);

  int frames() const { return frames_; }
  // The map (convention above); empty when no frame had a sky pixel.
  cv::Mat finish() const;

 private:
  int width_ = 0, height_ = 0, frames_ = 0;
  std::vector<float> sum_;           // RGB sums per texel
  std::vector<uint32_t> count_;      // sky pixels per texel
};

}  // namespace lfg::fusion
