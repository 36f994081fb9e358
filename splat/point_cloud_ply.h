#pragma once
// Plain point-cloud PLY for MeshLab, CloudCompare and Open3D: binary little endian, one vertex
// element with x y z (float), red green blue (uchar) and the per-point facts lfg4d knows as extra
// scalars: class (uchar, 0..6), confidence (float), frame (int, -1 for points fused over all frames),
// instance (int, -1 when none) and future (uchar, 1 for points from predicted frames).
#include <filesystem>
#include <string>
#include <vector>

#include "recon/scene.h"

namespace lfg::splat {

// A run of points that share a frame and a future flag; instance is per point (may be null).
struct CloudPart {
  const PointCloud* points = nullptr;
  int32_t frame = -1;
  bool future = false;
  const std::vector<int32_t>* instance = nullptr;
};

// Writes every part's points into one PLY, atomically.
void write_point_cloud_ply(const std::filesystem::path& path, const std::vector<CloudPart>& parts,
                           const std::string& comment = "");

}  // namespace lfg::splat
