#include "ui/camera_controller.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lfg::ui {

Eigen::Matrix4f blend_poses(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b, float u) {
  const Eigen::Quaternionf qa(Eigen::Matrix3f(a.topLeftCorner<3, 3>()));
  const Eigen::Quaternionf qb(Eigen::Matrix3f(b.topLeftCorner<3, 3>()));
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = qa.slerp(u, qb).normalized().toRotationMatrix();
  out.topRightCorner<3, 1>() = (1 - u) * a.topRightCorner<3, 1>() + u * b.topRightCorner<3, 1>();
  return out;
}

float fit_orbit_distance(const render::OrbitView& view, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                         float aspect, float margin) {
  // A corner at (x right, y down, z forward) from the target is at depth z + d from the camera; it is
  // in view when |x| <= (z + d) tan(half fov x) and |y| <= (z + d) tan(half fov y).
  const Eigen::Matrix3f axes = render::orbit_pose(view).topLeftCorner<3, 3>();
  const float tan_y = margin * std::tan(view.fov_y_deg * static_cast<float>(M_PI) / 360);
  const float tan_x = tan_y * std::max(aspect, 1e-3f);
  float distance = 1e-3f;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(), corner & 4 ? hi.z() : lo.z());
    const Eigen::Vector3f q = axes.transpose() * (p - view.target);
    distance = std::max({distance, std::abs(q.x()) / tan_x - q.z(), std::abs(q.y()) / tan_y - q.z()});
  }
  return distance;
}

void CameraController::frame_scene(const Scene4D& scene, const render::SceneScale& scale, float aspect) {
  orbit_ = render::OrbitView{};
  orbit_.target = scale.center;
  orbit_.elevation_deg = 30;
  if (!scene.cameras.empty()) {
    // Face the way the car drives: azimuth of the first camera's forward axis around the up axis (-y).
    const Eigen::Vector3f f = scene.cameras.front().cam_to_world.block<3, 1>(0, 2);
    orbit_.azimuth_deg = std::atan2(f.x(), f.z()) * 180.0f / static_cast<float>(M_PI);
  }
  orbit_.distance = fit_orbit_distance(orbit_, scale.lo, scale.hi, aspect);
  move_speed_ = std::max(0.2f * scale.extent, 1e-3f);
  have_last_ = false;
}

void CameraController::drag_rotate(float dx, float dy) {
  if (last_mode_ == CameraMode::Fly) {
    fly_pose_ = render::fly(fly_pose_, Eigen::Vector3f::Zero(), -0.2f * dx, -0.2f * dy);
  } else {
    orbit_ = render::orbit(orbit_, -0.3f * dx, 0.3f * dy);
  }
}

void CameraController::drag_pan(float dx, float dy, int view_height) {
  if (last_mode_ == CameraMode::Fly) {
    fly_move(Eigen::Vector3f(-dx, -dy, 0) * (move_speed_ / 200));
  } else {
    orbit_ = render::pan(orbit_, dx, dy, view_height);
  }
}

void CameraController::wheel(float steps, const render::Ray* cursor) {
  if (last_mode_ == CameraMode::Fly) {
    fly_move(Eigen::Vector3f(0, 0, steps * move_speed_ * 0.1f));
  } else {
    const float factor = std::pow(1.15f, steps);
    orbit_ = cursor ? render::zoom_toward(orbit_, factor, *cursor) : render::zoom(orbit_, factor);
  }
}

void CameraController::fly_move(const Eigen::Vector3f& move) { fly_pose_ = render::fly(fly_pose_, move, 0, 0); }

void CameraController::start_glide(double seconds) {
  if (!have_last_) return;
  glide_from_ = last_pose_;
  glide_left_ = glide_length_ = seconds;
}

render::Camera CameraController::camera(CameraMode mode, const Scene4D& scene, int cursor_camera, int width,
                                        int height, double dt) {
  if (mode == CameraMode::Fly && last_mode_ != CameraMode::Fly && have_last_) fly_pose_ = last_pose_;
  if (mode != last_mode_) start_glide();
  last_mode_ = mode;

  const SceneCamera* ego = cursor_camera >= 0 ? &scene.cameras[cursor_camera] : nullptr;
  render::Camera cam;
  switch (mode) {
    case CameraMode::Orbit: cam = render::orbit_camera(orbit_, width, height); break;
    case CameraMode::Fly:
      cam.cam_to_world = fly_pose_;
      cam.intrinsics = render::intrinsics_from_fov(fly_fov_deg_, width, height);
      cam.width = width;
      cam.height = height;
      break;
    case CameraMode::FollowEgo:
      if (!ego) return camera(CameraMode::Orbit, scene, cursor_camera, width, height, dt);
      cam.cam_to_world = render::follow_ego(ego->cam_to_world, 0.15f * move_speed_ * 5, 0.05f * move_speed_ * 5,
                                            0.1f * move_speed_ * 5);
      cam.intrinsics = render::intrinsics_from_fov(fly_fov_deg_, width, height);
      cam.width = width;
      cam.height = height;
      break;
    case CameraMode::ThroughFrame:
      if (!ego || !ego->intrinsics.valid()) return camera(CameraMode::Orbit, scene, cursor_camera, width, height, dt);
      // The whole frame and nothing beside it (the viewer draws bars over the rest), so the view and
      // the frame panel show the same picture.
      cam = render::camera_through_frame(ego->cam_to_world, ego->intrinsics, ego->width, ego->height, width, height,
                                         render::FrameFit::Letterbox);
      break;
  }
  cam.near_plane = std::max(1e-3f, move_speed_ * 0.002f);
  cam.far_plane = std::max(100.0f, move_speed_ * 500);
  if (glide_left_ > 0) {
    glide_left_ = std::max(0.0, glide_left_ - dt);
    const float u = static_cast<float>(1 - glide_left_ / glide_length_);
    const float smooth = u * u * (3 - 2 * u);
    cam.cam_to_world = blend_poses(glide_from_, cam.cam_to_world, smooth);
  }
  last_pose_ = cam.cam_to_world;
  have_last_ = true;
  return cam;
}

}  // namespace lfg::ui
