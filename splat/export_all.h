#pragma once
// Every export of a fused scene and its splats into one folder, each file written atomically, so
// `lfg4d fuse/run` and the viewer's export dialog produce the same layout (docs/fusion-and-outputs.md, "Exported files"):
//   splats_static.ply      3DGS PLY (INRIA layout) of the static splats
//   splats_static.splat    the same as antimatter15 .splat records, importance order
//   splats_static.spz      Niantic's SPZ (gzip), splats_static.sog PlayCanvas's SOG, splats_static.glb
//                          glTF with KHR_gaussian_splatting, splats_lod/lod-meta.json a SuperSplat
//                          level-of-detail set: compact and standard forms of the same static splats
//   splats_sequence/frame_NNNN.ply   the moving splats of each observed frame (when objects move); with
//                          sequence_with_static, static + moving (a self-contained frame, ~static size each)
//   cloud_static.ply, cloud_predicted.ply, cloud_dynamic.ply   point clouds for MeshLab & co.
//   scene.glb              cloud and camera frustums
//   trajectory_observed.txt, trajectory_predicted.txt           TUM trajectories
//   colmap/                sparse/0/{cameras,images,points3D}.txt and images/
//   sky.png                the scene's sky map (recon/fusion/sky_map.h), equirectangular RGBA with straight
//                          alpha, as three.js, Blender and others take an environment or background image
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "recon/scene.h"
#include "splat/colmap_export.h"
#include "splat/gaussian.h"
#include "splat/glb_export.h"
#include "splat/lod_set.h"

namespace lfg::splat {

struct ExportOptions {
  int sh_degree = 3;  // 3 = the exact INRIA layout; 0 writes no f_rest (smaller, for tolerant viewers)
  bool splat_ply = true, splat_binary = true, sequence = true, point_clouds = true, glb = true, tum = true,
       colmap = true, sky = true;
  // The compact standard forms, off by default (the defaults are the files every earlier run wrote).
  bool splat_spz = false, splat_sog = false, splat_gltf = false, splat_lod = false;
  // Each sequence frame also holds every static splat, for players that show one file at a time. Off by
  // default: the static world is splats_static.ply once, instead of once per frame (51 frames of KITTI
  // made a 6.75 GB sequence that way).
  bool sequence_with_static = false;
  GlbOptions glb_options;
  ColmapOptions colmap_options;
  LodOptions lod_options;
};

// The static splats' file formats, chosen by name (`--format ply,spz` on fuse and run) or by a
// checkbox (the viewer's Export): one table for both.
struct SplatFormat {
  const char* name;   // in --format
  const char* label;  // what and which file, for the Export dialog's tooltip
  bool ExportOptions::*enabled;
};
const std::vector<SplatFormat>& splat_formats();
// Enables exactly the formats of a comma-separated LIST (e.g. "ply,splat,spz"); throws lfg::Error
// naming an unknown one and the known ones.
void set_splat_formats(ExportOptions& options, const std::string& list);
// The enabled formats' names, comma-separated (the default of --format: splat_format_list({})).
std::string splat_format_list(const ExportOptions& options);

struct ExportedFile {
  std::filesystem::path path;  // a file, or a folder for the sequence and the COLMAP model
  std::string description;     // e.g. "3DGS PLY, 123456 splats"
};

// Writes the chosen exports into DIR (created when missing). Throws lfg::Error naming the file that
// failed; files finished before stay complete, none is left half-written.
// Bytes the splat sequence of `options` would take (0 when export_all writes none), so a caller can
// say how large a full-frame sequence is before writing it.
uint64_t sequence_bytes(const Scene4D& scene, const GaussianScene& splats, const ExportOptions& options);

std::vector<ExportedFile> export_all(const Scene4D& scene, const GaussianScene& splats, const std::filesystem::path& dir,
                                     const ExportOptions& options = {});

}  // namespace lfg::splat
