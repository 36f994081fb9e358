#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lfg::render {
namespace {

constexpr float kPi = 3.14159265358979f;
float radians(float deg) { return deg * kPi / 180.0f; }
const Eigen::Vector3f kWorldDown = Eigen::Vector3f::UnitY();  // OpenCV axes: up is -y

}  // namespace

Eigen::Matrix4f Camera::world_to_camera() const {
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  const Eigen::Matrix3f r = cam_to_world.topLeftCorner<3, 3>();
  out.topLeftCorner<3, 3>() = r.transpose();
  out.topRightCorner<3, 1>() = -r.transpose() * cam_to_world.topRightCorner<3, 1>();
  return out;
}

Eigen::Matrix4f Camera::projection() const {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float n = near_plane, f = far_plane;
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 2 * intrinsics.fx / w;
  p(0, 2) = 2 * (intrinsics.cx + 0.5f) / w - 1;
  p(1, 1) = -2 * intrinsics.fy / h;  // OpenCV v grows downwards, GL y upwards
  p(1, 2) = -(2 * (intrinsics.cy + 0.5f) / h - 1);
  p(2, 2) = (f + n) / (f - n);
  p(2, 3) = -2 * f * n / (f - n);
  p(3, 2) = 1;
  return p;
}

std::optional<Eigen::Vector3f> Camera::project(const Eigen::Vector3f& world) const {
  const Eigen::Vector3f c = (world_to_camera() * world.homogeneous()).head<3>();
  if (c.z() <= 0) return std::nullopt;
  return Eigen::Vector3f(intrinsics.fx * c.x() / c.z() + intrinsics.cx, intrinsics.fy * c.y() / c.z() + intrinsics.cy,
                         c.z());
}

Intrinsics intrinsics_from_fov(float fov_y_deg, int width, int height) {
  Intrinsics k;
  k.fy = 0.5f * height / std::tan(radians(fov_y_deg) / 2);
  k.fx = k.fy;
  k.cx = 0.5f * (width - 1);
  k.cy = 0.5f * (height - 1);
  return k;
}

Intrinsics rescale_intrinsics(const Intrinsics& k, int source_width, int source_height, int width, int height,
                              bool letterbox) {
  // Continuous image coordinates (pixel edges at 0..W) scale about the image centre: x' = s x + offset.
  const float sx = static_cast<float>(width) / source_width, sy = static_cast<float>(height) / source_height;
  const float s = letterbox ? std::min(sx, sy) : std::max(sx, sy);
  const float ox = 0.5f * (width - s * source_width), oy = 0.5f * (height - s * source_height);
  Intrinsics out;
  out.fx = k.fx * s;
  out.fy = k.fy * s;
  out.cx = s * (k.cx + 0.5f) + ox - 0.5f;
  out.cy = s * (k.cy + 0.5f) + oy - 0.5f;
  return out;
}

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& down) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f right = down.cross(f);
  if (right.norm() < 1e-6f) right = Eigen::Vector3f::UnitZ().cross(f);  // looking straight up or down
  if (right.norm() < 1e-6f) right = Eigen::Vector3f::UnitX();
  right.normalize();
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  pose.block<3, 1>(0, 0) = right;
  pose.block<3, 1>(0, 1) = f.cross(right);
  pose.block<3, 1>(0, 2) = f;
  pose.block<3, 1>(0, 3) = eye;
  return pose;
}

Eigen::Matrix4f orbit_pose(const OrbitView& view) {
  const float az = radians(view.azimuth_deg), el = radians(std::clamp(view.elevation_deg, -89.0f, 89.0f));
  const Eigen::Vector3f horizontal(std::sin(az), 0, std::cos(az));
  const Eigen::Vector3f direction = std::cos(el) * horizontal + std::sin(el) * kWorldDown;  // eye -> target
  return look_at(view.target - view.distance * direction, view.target, kWorldDown);
}

Camera orbit_camera(const OrbitView& view, int width, int height) {
  Camera cam;
  cam.cam_to_world = orbit_pose(view);
  cam.intrinsics = intrinsics_from_fov(view.fov_y_deg, width, height);
  cam.width = width;
  cam.height = height;
  cam.near_plane = std::max(1e-3f, view.distance * 1e-3f);
  cam.far_plane = std::max(2000.0f, view.distance * 100);
  return cam;
}

OrbitView orbit(OrbitView view, float d_azimuth_deg, float d_elevation_deg) {
  view.azimuth_deg = std::remainder(view.azimuth_deg + d_azimuth_deg, 360.0f);
  view.elevation_deg = std::clamp(view.elevation_deg + d_elevation_deg, -89.0f, 89.0f);
  return view;
}

OrbitView pan(OrbitView view, float dx_pixels, float dy_pixels, int height) {
  const Eigen::Matrix4f pose = orbit_pose(view);
  const float metres_per_pixel = view.distance * 2 * std::tan(radians(view.fov_y_deg) / 2) / height;
  view.target -= metres_per_pixel * (dx_pixels * pose.block<3, 1>(0, 0) + dy_pixels * pose.block<3, 1>(0, 1));
  return view;
}

OrbitView zoom(OrbitView view, float factor, float min_distance, float max_distance) {
  if (factor > 0) view.distance = std::clamp(view.distance / factor, min_distance, max_distance);
  return view;
}

OrbitView zoom_toward(OrbitView view, float factor, const Ray& ray) {
  OrbitView zoomed = zoom(view, factor);
  const Eigen::Vector3f eye = orbit_pose(view).topRightCorner<3, 1>();
  const Eigen::Vector3f forward = (view.target - eye).normalized();
  const float facing = ray.direction.dot(forward);
  if (facing <= 1e-6f) return zoomed;
  const Eigen::Vector3f p = ray.origin + ((view.target - ray.origin).dot(forward) / facing) * ray.direction;
  // The eye moves toward p by the distance's ratio along the same view direction, so p keeps its pixel.
  const float kept = zoomed.distance / view.distance;
  zoomed.target = p + kept * (view.target - p);
  return zoomed;
}

Eigen::Matrix4f fly(const Eigen::Matrix4f& cam_to_world, const Eigen::Vector3f& move_right_down_forward,
                    float yaw_deg, float pitch_deg) {
  const Eigen::Matrix3f r = cam_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3f eye = cam_to_world.topRightCorner<3, 1>() + r * move_right_down_forward;
  // Yaw about the world's vertical (positive turns right), pitch about the camera's right axis
  // (positive looks up); a pitch that would pass the vertical is dropped.
  Eigen::Vector3f f = Eigen::AngleAxisf(radians(yaw_deg), kWorldDown) * r.col(2);
  const Eigen::Vector3f right = kWorldDown.cross(f).normalized();
  const Eigen::Vector3f pitched = Eigen::AngleAxisf(radians(pitch_deg), right) * f;
  if (std::abs(pitched.normalized().dot(kWorldDown)) < 0.995f) f = pitched;
  return look_at(eye, eye + f, kWorldDown);
}

Eigen::Matrix4f follow_ego(const Eigen::Matrix4f& ego_cam_to_world, float behind, float above, float ahead) {
  const Eigen::Vector3f c = ego_cam_to_world.topRightCorner<3, 1>();
  const Eigen::Vector3f f = ego_cam_to_world.block<3, 1>(0, 2);
  const Eigen::Vector3f down = ego_cam_to_world.block<3, 1>(0, 1);
  return look_at(c - behind * f - above * down, c + ahead * f, down);
}

Camera camera_through_frame(const Eigen::Matrix4f& cam_to_world, const Intrinsics& k, int source_width,
                            int source_height, int width, int height, FrameFit fit) {
  Camera cam;
  cam.cam_to_world = cam_to_world;
  cam.intrinsics = rescale_intrinsics(k, source_width, source_height, width, height, fit == FrameFit::Letterbox);
  cam.width = width;
  cam.height = height;
  return cam;
}

Eigen::Vector4f frame_rect(int source_width, int source_height, int width, int height, FrameFit fit) {
  const float sx = static_cast<float>(width) / source_width, sy = static_cast<float>(height) / source_height;
  const float s = fit == FrameFit::Letterbox ? std::min(sx, sy) : std::max(sx, sy);
  const float w = s * source_width, h = s * source_height;
  const float x0 = 0.5f * (width - w), y0 = 0.5f * (height - h);
  return {x0, y0, x0 + w, y0 + h};
}

Ray pixel_ray(const Camera& camera, float u, float v) {
  const Intrinsics& k = camera.intrinsics;
  const Eigen::Vector3f local((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
  return {camera.position(), (camera.cam_to_world.topLeftCorner<3, 3>() * local).normalized()};
}

std::vector<Eigen::Vector3f> FrustumShape::corners() const {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float us[4] = {-0.5f, w - 0.5f, w - 0.5f, -0.5f}, vs[4] = {-0.5f, -0.5f, h - 0.5f, h - 0.5f};
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3f local((us[i] - intrinsics.cx) / intrinsics.fx * depth,
                                (vs[i] - intrinsics.cy) / intrinsics.fy * depth, depth);
    out.push_back((cam_to_world * local.homogeneous()).head<3>());
  }
  return out;
}

std::optional<float> ray_triangle(const Ray& ray, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
  const Eigen::Vector3f e1 = b - a, e2 = c - a;
  const Eigen::Vector3f p = ray.direction.cross(e2);
  const float det = e1.dot(p);
  if (std::abs(det) < 1e-9f) return std::nullopt;
  const Eigen::Vector3f s = ray.origin - a;
  const float u = s.dot(p) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Eigen::Vector3f q = s.cross(e1);
  const float v = ray.direction.dot(q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const float t = e2.dot(q) / det;
  if (t <= 0) return std::nullopt;
  return t;
}

int pick_frustum(const Ray& ray, const std::vector<FrustumShape>& frustums) {
  int best = -1;
  float best_t = INFINITY;
  for (size_t i = 0; i < frustums.size(); ++i) {
    const auto k = frustums[i].corners();
    const Eigen::Vector3f apex = frustums[i].cam_to_world.topRightCorner<3, 1>();
    const Eigen::Vector3f tris[6][3] = {{apex, k[0], k[1]}, {apex, k[1], k[2]}, {apex, k[2], k[3]},
                                        {apex, k[3], k[0]}, {k[0], k[1], k[2]}, {k[0], k[2], k[3]}};
    for (const auto& t : tris)
      if (auto hit = ray_triangle(ray, t[0], t[1], t[2]); hit && *hit < best_t) {
        best_t = *hit;
        best = static_cast<int>(i);
      }
  }
  return best;
}

}  // namespace lfg::render
