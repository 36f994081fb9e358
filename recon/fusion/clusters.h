#pragma once
// Moving pixels of one frame grouped into objects: connected regions in the image whose neighbouring
// pixels are also close in 3D (so a car in front of another splits at the depth jump), small regions
// dropped as noise, then regions that come close in 3D merged (one car cut in two by a pole).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lfg::fusion {

struct ClusterOptions {
  float link_rtol = 0.05f;   // 4-neighbours link when their 3D distance is below this * depth
  float merge_rtol = 0.03f;  // regions whose points come closer than this * depth merge
  int min_pixels = 0;        // smaller regions are noise; 0 = max(8, pixels / 4000)
};

struct Cluster {
  std::vector<uint32_t> pixels;  // row-major pixel indices
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  float radius = 0;              // RMS distance of the points from the centroid
  uint8_t label = 6;             // majority semantic class (background when unknown)
};

struct FrameGeometry {
  int width = 0, height = 0;
  const float* world = nullptr;    // W*H*3 world points (the fusion's world frame)
  const float* depth = nullptr;    // W*H distance along the optical axis, world units
  const uint8_t* labels = nullptr; // W*H semantic classes, or null
};

std::vector<Cluster> cluster_pixels(const FrameGeometry& frame, const std::vector<uint8_t>& mask,
                                    const ClusterOptions& options);

// Fills a cluster's centroid, radius and label from its pixels (non-empty).
void describe_cluster(const FrameGeometry& frame, Cluster& cluster);

}  // namespace lfg::fusion
