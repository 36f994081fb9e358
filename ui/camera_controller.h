#pragma once
// The 3D view's camera for each camera mode (orbit, fly, follow the ego car, through the frame at the
// cursor) and the mouse and keys that move it. A mode switch or a click on a frustum glides to the new
// view instead of jumping. Plain maths over render/camera.h, no GL.
#include <Eigen/Core>

#include "recon/scene.h"
#include "render/camera.h"
#include "render/scene_layers.h"
#include "ui/view_settings.h"

namespace lfg::ui {

class CameraController {
 public:
  // Orbit around the scene's centre from behind and above the first camera, at the distance where the
  // scene's robust bounding box just fits a view of ASPECT (width / height) both across and up.
  void frame_scene(const Scene4D& scene, const render::SceneScale& scale, float aspect);

  // Mouse input in the 3D view (pixels): left drag turns (orbit, or looks around when flying), right or
  // middle drag pans, the wheel zooms (orbit) or moves forward (fly).
  void drag_rotate(float dx, float dy);
  void drag_pan(float dx, float dy, int view_height);
  // CURSOR: the ray through the cursor, which orbit zoom moves toward (null: toward the target).
  void wheel(float steps, const render::Ray* cursor = nullptr);
  // Fly mode: move along the camera's right, down and forward axes by MOVE (scene units).
  void fly_move(const Eigen::Vector3f& move);
  float move_speed() const { return move_speed_; }  // scene units per second for the fly keys

  // The camera to draw with for MODE; CURSOR_CAMERA is the scene camera at the cursor (-1 when none).
  // DT advances the glide between views.
  render::Camera camera(CameraMode mode, const Scene4D& scene, int cursor_camera, int width, int height, double dt);
  // Starts a glide from the current view (call when the mode or the followed camera jumps).
  void start_glide(double seconds = 0.4);
  bool gliding() const { return glide_left_ > 0; }
  const render::OrbitView& orbit_view() const { return orbit_; }

 private:
  render::OrbitView orbit_;
  Eigen::Matrix4f fly_pose_ = Eigen::Matrix4f::Identity();
  float fly_fov_deg_ = 60, move_speed_ = 5;
  CameraMode last_mode_ = CameraMode::Orbit;
  bool have_last_ = false;
  Eigen::Matrix4f last_pose_ = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f glide_from_ = Eigen::Matrix4f::Identity();
  double glide_left_ = 0, glide_length_ = 0;
};

// The distance from VIEW's target at which every corner of the box [LO, HI] lies inside VIEW's frustum
// for ASPECT (width / height), MARGIN being the fraction of the half-width and half-height it may fill.
float fit_orbit_distance(const render::OrbitView& view, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                         float aspect, float margin = 0.92f);

// Rigid pose between A (u = 0) and B (u = 1): lerp of the position, slerp of the rotation.
Eigen::Matrix4f blend_poses(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b, float u);

}  // namespace lfg::ui
