#pragma once
// Turns the scene, the layer settings and what is visible at the cursor into the renderer's layers
// (render/layers.h). Plain CPU work, no GL: the static part runs on a worker thread when settings
// change; the per-time part is small and is rebuilt when the cursor reaches another frame.
#include <Eigen/Core>
#include <vector>

#include "recon/scene.h"
#include "render/color_maps.h"
#include "render/layers.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"
#include "splat/gaussian.h"
#include "ui/view_settings.h"
#include "recon/scene_at_time.h"

namespace lfg::ui {


// Colour of one point under MODE. DEPTH01 is its normalised distance from the ego camera; MOVING and
// FUTURE say whether it belongs to a moving thing and to a predicted frame.
render::Rgb8 point_color(ColorMode mode, const std::array<uint8_t, 3>& rgb, uint8_t label, float confidence,
                         float depth01, bool moving, bool future);

// Points of CLOUD that pass the filters, coloured; DEPTH_ORIGIN is the ego camera at the cursor.
void append_points(const PointCloud& cloud, const LayerSettings& layers, const Eigen::Vector3f& depth_origin,
                   float depth_range, bool moving, bool future, render::PointLayer& out);
// Gaussians that pass the filters, scaled by the splat scale and recoloured unless the mode is RGB.
void append_splats(const std::vector<splat::Gaussian>& gaussians, const LayerSettings& layers,
                   const Eigen::Vector3f& depth_origin, float depth_range, bool moving, render::Rgb8* tint,
                   std::vector<splat::Gaussian>& out);

// What changes only with the settings (and, in depth mode, with the ego camera).
struct StaticLayers {
  render::PointLayer points;
  std::vector<splat::Gaussian> splats;
};
StaticLayers build_static_layers(const Scene4D& scene, const splat::GaussianScene* gaussians,
                                 const LayerSettings& layers, const Eigen::Vector3f& depth_origin,
                                 const render::SceneScale& scale);

// What changes with the cursor: moving points and splats, cameras, trajectory, instances, grid, the
// current frame's image in its frustum. SELECTED is a camera to highlight (-1 for none).
struct TimeLayers {
  render::PointLayer points;
  std::vector<splat::Gaussian> splats;  // the moving objects' splats at t (without the static ones)
  render::LineLayer lines;
  std::vector<render::ImageQuad> images;
};
TimeLayers build_time_layers(const Scene4D& scene, const splat::GaussianScene* gaussians, const LayerSettings& layers,
                             const VisibleAt& visible, double t, int selected, const render::SceneScale& scale);

// Observed frames blue, predicted ones red, as in the paper's figures (and `lfg4d render`); the frame
// at the cursor yellow.
using render::kObservedColor;
using render::kPredictedColor;
inline constexpr render::Rgba8 kCurrentColor = {255, 230, 80, 255};

}  // namespace lfg::ui
