#pragma once
// A COLMAP text model a 3DGS trainer starts from: ROOT/sparse/0/{cameras,images,points3D}.txt and
// ROOT/images/frame_NNNNNN.png. One PINHOLE camera per observed frame (principal point shifted by
// half a pixel to COLMAP's pixel-centre convention, intrinsics scaled to the written image's size),
// world-to-camera poses (qvec w first, tvec), the static cloud as points3D without tracks.
#include <filesystem>
#include <string>

#include "recon/scene.h"

namespace lfg::splat {

struct ColmapOptions {
  bool write_images = true;  // PNGs of the frames (when the scene has them)
};

struct ColmapSummary {
  size_t images = 0, images_written = 0, points = 0;
};

// Image file name of a video frame inside ROOT/images.
std::string colmap_image_name(int frame_index);

// Writes every file atomically. Throws lfg::Error naming the file when a camera lacks intrinsics.
ColmapSummary write_colmap_model(const std::filesystem::path& root, const Scene4D& scene,
                                 const ColmapOptions& options = {});

}  // namespace lfg::splat
