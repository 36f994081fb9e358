#pragma once
// Picking in the 3D view: which camera frustum (or any marker) lies under the mouse. Plain maths on
// a view-projection matrix, so tests check it without GL.
#include <Eigen/Core>
#include <vector>

namespace lfg::ui {

struct Viewport {
  int width = 1, height = 1;  // pixels; y grows downward as in ImGui
};

// Pixel position of world point P under VIEW_PROJ (OpenGL clip space); false when behind the camera.
bool project_to_pixel(const Eigen::Matrix4f& view_proj, const Viewport& viewport, const Eigen::Vector3f& p,
                      Eigen::Vector2f* pixel, float* ndc_depth = nullptr);

// Index of the point of CENTRES nearest the mouse on screen within RADIUS pixels (the nearest in
// depth among equally close ones), -1 when none is.
int pick_nearest(const std::vector<Eigen::Vector3f>& centres, const Eigen::Matrix4f& view_proj,
                 const Viewport& viewport, const Eigen::Vector2f& mouse, float radius);

// What the user has selected: a camera (frame) and an instance, -1 for none.
struct Selection {
  int camera = -1;
  int instance = -1;
};

}  // namespace lfg::ui
