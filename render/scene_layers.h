#pragma once
// The one builder of a scene's 3D picture at a time t, used by `lfg4d render` and the viewer: the point
// cloud (or splats) in one of the colourings, camera frustums with the current frame's image, the ego
// trajectory (observed blue, predicted red, as in the LFG paper's figures), a ground grid, and boxes and
// trails of moving instances. What is current at t is recon/scene_at_time.h's rule; sizes come from
// the scene's measured scale (render/scene_scale.h). The viewer keeps the two halves apart (the static
// half is rebuilt only when settings change); `scene_layers` is both at once. Plain CPU code, no GL.
#include <Eigen/Core>
#include <vector>

#include "recon/scene.h"
#include "recon/scene_at_time.h"
#include "render/camera.h"
#include "render/color_maps.h"
#include "render/layer_options.h"
#include "render/layers.h"
#include "render/scene_scale.h"
#include "splat/gaussian.h"

namespace lfg::render {

// Observed frames blue, predicted ones red (the paper's figures); the frame at the cursor yellow.
inline constexpr Rgba8 kObservedColor = {40, 110, 255, 255};
inline constexpr Rgba8 kPredictedColor = {235, 40, 40, 255};
inline constexpr Rgba8 kCurrentColor = {255, 230, 80, 255};
// Motion colouring: moving things orange, the rest grey.
inline constexpr Rgb8 kMovingColor = {255, 120, 30}, kStillColor = {70, 70, 80};

// Without all_frustums, frustums are drawn for the frames within this many frame periods of t.
inline constexpr int kFrustumTrailFrames = 5;
// Predicted content in RGB colouring is blended this far toward kPredictedColor, so it stands out in 3D.
inline constexpr float kPredictedTint = 0.35f;

// Colour of one point under COLORING. DEPTH01 is its distance from the ego camera at t over twice the
// scene's extent; MOVING and FUTURE say whether it belongs to a moving thing and to a predicted frame.
Rgb8 point_color(PointColoring coloring, const std::array<uint8_t, 3>& rgb, uint8_t label, float confidence,
                 float depth01, bool moving, bool future);

// What changes only with the options (and, in depth colouring, with the ego camera DEPTH_ORIGIN): the
// static cloud (and the predicted one) as points, or the static splats.
struct StaticLayers {
  PointLayer points;
  std::vector<splat::Gaussian> splats;
  cv::Mat sky;  // the scene's sky map when LayerOptions::sky (shared, not copied)
};
StaticLayers build_static_layers(const Scene4D& scene, const splat::GaussianScene* gaussians,
                                 const LayerOptions& options, const Eigen::Vector3f& depth_origin,
                                 const SceneScale& scale);

// What changes with t: moving points and splats, cameras, trajectory, instances, grid, the current
// frame's image in its frustum. SELECTED is a camera to highlight (-1 for none).
struct TimeLayers {
  PointLayer points;
  std::vector<splat::Gaussian> splats;  // the moving objects' splats at t (without the static ones)
  LineLayer lines;
  std::vector<ImageQuad> images;
};
TimeLayers build_time_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerOptions& options,
                             const VisibleAt& visible, double t, int selected, const SceneScale& scale);

// The ego camera's centre at VISIBLE (the scene's centre before the first frame): where depth
// colouring measures from.
Eigen::Vector3f depth_origin(const Scene4D& scene, const VisibleAt& visible, const SceneScale& scale);

// The point clouds drawn at VISIBLE (as points, or as the splats made from them) and what each is:
// the one rule the builders above and the point picker (render/point_pick.h) share.
enum class PointSet { Static, Predicted, Moving };
struct DrawnPoints {
  PointSet set = PointSet::Static;
  const PointCloud* cloud = nullptr;
  const DynamicFrame* frame = nullptr;  // the moving points' frame
};
std::vector<DrawnPoints> drawn_point_sets(const Scene4D& scene, const LayerOptions& options, const VisibleAt& visible);
// Whether a point of class LABEL, confidence CONF at P passes the class, confidence and floater
// (LayerOptions::max_distance) filters.
bool draws_point(const LayerOptions& options, const SceneScale& scale, uint8_t label, float confidence,
                 const Eigen::Vector3f& p);

// Indices of the cameras whose frustums are drawn at t (what a click can pick): those that pass the
// frame filter, and without all_frustums only those within kFrustumTrailFrames frame periods of t.
std::vector<int> drawn_cameras(const Scene4D& scene, const LayerOptions& options, double t);
// The frame index the current prediction was made from at VISIBLE: the frame at t's own source when
// it is predicted, else the latest observed frame at or before t that has predictions; -1 for none.
// Its future path is drawn bright, the other windows' faint.
int current_prediction_source(const Scene4D& scene, const VisibleAt& visible, double t);

// Both halves at t, as the viewer draws them (static layers under the time layers).
SceneLayers scene_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerOptions& options,
                         const VisibleAt& visible, double t, const SceneScale& scale);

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
