#include "render/view_lod.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace lfg::render {

namespace {
// A cell holds this many of the coarsest level's voxels a side: small enough that one level suits
// its whole depth range, large enough that cells stay few.
constexpr float kCellVoxels = 4;
}  // namespace

ViewLod::ViewLod(std::vector<splat::LodLevel> levels) : levels_(std::move(levels)) {
  if (levels_.empty()) return;
  float cell = levels_.back().voxel * kCellVoxels;
  if (!(cell > 0)) cell = 1e30f;  // one level only: one cell
  std::unordered_map<uint64_t, size_t> index;
  for (size_t level = 0; level < levels_.size(); ++level) {
    const std::vector<splat::Gaussian>& splats = levels_[level].splats;
    for (uint32_t i = 0; i < splats.size(); ++i) {
      const Eigen::Vector3f c = (splats[i].position / cell).array().floor();
      const auto part = [](float v) { return static_cast<uint64_t>(static_cast<int64_t>(v) + (1 << 20)) & 0x1fffff; };
      const uint64_t key = part(c.x()) | (part(c.y()) << 21) | (part(c.z()) << 42);
      auto [it, fresh] = index.try_emplace(key, cells_.size());
      if (fresh) {
        cells_.push_back({splats[i].position, splats[i].position, std::vector<std::vector<uint32_t>>(levels_.size())});
      }
      Cell& target = cells_[it->second];
      target.lo = target.lo.cwiseMin(splats[i].position);
      target.hi = target.hi.cwiseMax(splats[i].position);
      target.members[level].push_back(i);
    }
  }
}

std::vector<splat::Gaussian> ViewLod::select(const Camera& camera, float pixels) const {
  std::vector<splat::Gaussian> out;
  if (levels_.empty()) return out;
  const Eigen::Matrix4f world_to_camera = camera.world_to_camera();
  const Eigen::Vector3f eye = camera.position();
  const float focal = std::max(camera.intrinsics.fx, camera.intrinsics.fy);
  for (const Cell& cell : cells_) {
    const Eigen::Vector3f centre = 0.5f * (cell.lo + cell.hi);
    const float radius = 0.5f * (cell.hi - cell.lo).norm();
    const float depth = (world_to_camera.topLeftCorner<3, 3>() * centre + world_to_camera.topRightCorner<3, 1>()).z();
    if (depth + radius <= camera.near_plane) continue;  // wholly behind the camera
    // Distance to the nearest point of the cell: its nearest splat sets how fine it must be.
    const float distance = std::max((eye - eye.cwiseMax(cell.lo).cwiseMin(cell.hi)).norm(), camera.near_plane);
    size_t level = 0;
    while (level + 1 < levels_.size() && focal * levels_[level + 1].voxel / distance <= pixels) ++level;
    const std::vector<splat::Gaussian>& splats = levels_[level].splats;
    for (uint32_t i : cell.members[level]) out.push_back(splats[i]);
  }
  return out;
}

}  // namespace lfg::render
