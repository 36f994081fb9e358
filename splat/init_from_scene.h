#pragma once
// Gaussians from a fused scene: one splat per static voxel point and one per point of each moving
// object (in the object's own frame, carried by its per-frame poses). Sizes follow the 3DGS rule
// (RMS distance to the 3 nearest neighbours), colour comes from the points, opacity from confidence.
#include "recon/scene.h"
#include "splat/gaussian.h"

namespace lfg::splat {

enum class SplatShape {
  Isotropic,    // spheres (the 3DGS initialisation)
  PcaOriented,  // ellipsoids along the principal axes of the neighbourhood (flat on surfaces)
};

struct InitOptions {
  int neighbours = 3;             // for the size
  SplatShape shape = SplatShape::Isotropic;
  int shape_neighbours = 10;      // for the PCA axes
  float min_axis_ratio = 0.1f;    // PCA: thinnest axis at least this fraction of the splat's size
  float scale_factor = 1;         // multiplies every size
  // Size clamps in world units; 0 = from the scene's voxel size (0.1x and 3x), or unclamped without one.
  float min_scale = 0, max_scale = 0;
  // opacity = confidence clamped to [min_opacity, max_opacity].
  float min_opacity = 0.05f, max_opacity = 0.99f;
  int threads = 0;                // 0 = every core
};

// Gaussians for one point set (positions in whatever frame the points are in).
std::vector<Gaussian> gaussians_from_points(const PointCloud& points, float voxel_size, const InitOptions& options = {});

GaussianScene init_from_scene(const Scene4D& scene, const InitOptions& options = {});

}  // namespace lfg::splat
