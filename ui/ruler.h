#pragma once
// The measuring tool's rulers in the 3D view, as segments for the renderer's line pass (render/layers.h;
// the view draws them as its overlay, over the points and splats of the road they lie on):
// each measurement a line from end to end with a tick at every round step along it (1, 2 or 5 times a
// power of ten, in metres when the scene has them, else in its units) and a longer one at each end; a
// measurement to the road also a cross on the road at its foot; a first end still waiting for its
// second a small star. Their words go beside them on screen (ruler_labels). Plain CPU code, no GL.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "recon/scene.h"
#include "render/camera.h"
#include "render/layers.h"
#include "ui/measure_tool.h"

namespace lfg::ui {

inline constexpr render::Rgba8 kRulerColor = {90, 255, 140, 255};
inline constexpr int kRulerMaxTicks = 20;

// The ruler's step for a measurement LENGTH long: the largest 1, 2 or 5 times a power of ten that leaves
// at most kRulerMaxTicks steps in it (same units as LENGTH; 0 for a length of 0).
double ruler_step(double length);

// Adds the tool's rulers to LINES. UP: the scene's up direction (ticks lie across it, flat on the
// road); MARK: the size of the waiting end's star and the smallest tick (world units; the view passes
// one from the scene's size, so marks show at any scale).
void add_rulers(const MeasureTool& tool, const Scene4D& scene, const Eigen::Vector3f& up, float mark,
                render::LineLayer& lines);

// Where each measurement's label goes on CAMERA's image: the pixel of its ruler's middle, with
// measurement_label's words; measurements behind the camera have none.
struct RulerLabel {
  Eigen::Vector2f pixel{0, 0};
  std::string text;
};
std::vector<RulerLabel> ruler_labels(const MeasureTool& tool, const Scene4D& scene, const render::Camera& camera);

}  // namespace lfg::ui
