#pragma once
// Every export of a fused scene and its splats into one folder, each file written atomically, so
// `lfg4d fuse/run` and the viewer's export dialog produce the same layout (see the README):
//   splats_static.ply      3DGS PLY (INRIA layout) of the static splats
//   splats_static.splat    the same as antimatter15 .splat records, importance order
//   splats_sequence/frame_NNNN.ply   static + moving splats per observed frame (when objects move)
//   cloud_static.ply, cloud_predicted.ply, cloud_dynamic.ply   point clouds for MeshLab & co.
//   scene.glb              cloud and camera frustums
//   trajectory_observed.txt, trajectory_predicted.txt           TUM trajectories
//   colmap/                sparse/0/{cameras,images,points3D}.txt and images/
#include <filesystem>
#include <string>
#include <vector>

#include "recon/scene.h"
#include "splat/colmap_export.h"
#include "splat/gaussian.h"
#include "splat/glb_export.h"

namespace lfg::splat {

struct ExportOptions {
  int sh_degree = 3;  // 3 = the exact INRIA layout; 0 writes no f_rest (smaller, for tolerant viewers)
  bool splat_ply = true, splat_binary = true, sequence = true, point_clouds = true, glb = true, tum = true,
       colmap = true;
  bool sequence_with_static = true;  // SuperSplat replaces the whole scene per frame, so keep the world in
  GlbOptions glb_options;
  ColmapOptions colmap_options;
};

struct ExportedFile {
  std::filesystem::path path;  // a file, or a folder for the sequence and the COLMAP model
  std::string description;     // e.g. "3DGS PLY, 123456 splats"
};

// Writes the chosen exports into DIR (created when missing). Throws lfg::Error naming the file that
// failed; files finished before stay complete, none is left half-written.
std::vector<ExportedFile> export_all(const Scene4D& scene, const GaussianScene& splats, const std::filesystem::path& dir,
                                     const ExportOptions& options = {});

}  // namespace lfg::splat
