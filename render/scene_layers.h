#pragma once
// Turns a fused Scene4D (and optionally its Gaussian splats) at a time t into draw layers: the point
// cloud in one of the colourings, camera frustums with their frame images, the ego trajectory (observed
// blue, predicted red, as in the LFG paper's figures), a ground grid, and boxes and trails of moving
// instances. Plain CPU code, shared by `lfg4d render` and the viewer.
#include <optional>

#include "recon/scene.h"
#include "render/camera.h"
#include "render/layers.h"
#include "splat/gaussian.h"

namespace lfg::render {

enum class PointColoring { Rgb, Semantic, Depth, Confidence, Motion, ObservedPredicted };
const char* point_coloring_name(PointColoring c);
PointColoring parse_point_coloring(const std::string& text);  // throws lfg::Error on unknown names

struct SceneLayerOptions {
  double time = 0;
  PointColoring coloring = PointColoring::Rgb;
  float point_size_px = 2;
  bool static_points = true, predicted_points = true, dynamic_points = true;
  bool frustums = true, frustum_images = true, trajectory = true, grid = true, boxes = true, trails = true;
  float frustum_depth = 0.6f;  // metres from a camera centre to its drawn image plane
  float grid_spacing = 2;      // metres
  int grid_cells = 40;         // per side
};

// The observed / predicted colours of the paper's figures.
inline constexpr Rgba8 kObservedColor = {40, 110, 255, 255};
inline constexpr Rgba8 kPredictedColor = {235, 40, 40, 255};

// DEPTH_CAMERA is needed for PointColoring::Depth (colours by that camera's depth); ignored otherwise.
SceneLayers scene_layers(const Scene4D& scene, const SceneLayerOptions& options,
                         const Camera* depth_camera = nullptr);

// Colours of POSITIONS by their depth in CAMERA (turbo, near blue to far red, over the 2nd..98th
// percentile of the visible depths).
std::vector<std::array<uint8_t, 3>> colors_by_depth(const std::vector<Eigen::Vector3f>& positions,
                                                    const Camera& camera);

// Height (world y, OpenCV axes: down is +y) of the ground: the median y of road points when there are
// enough, else 1.5 m below the first camera.
float ground_height(const Scene4D& scene);

void add_frustum(LineLayer& lines, const FrustumShape& frustum, const Rgba8& color);
// The 12 edges of the box [lo, hi] placed by the rigid POSE.
void add_box(LineLayer& lines, const Eigen::Matrix4f& pose, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
             const Rgba8& color);
// A square grid of CELLS x CELLS lines SPACING apart on the plane y = HEIGHT around CENTRE (x, z).
void add_ground_grid(LineLayer& lines, const Eigen::Vector3f& centre, float height, float spacing, int cells,
                     const Rgba8& color);

}  // namespace lfg::render
