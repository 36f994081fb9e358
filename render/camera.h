#pragma once
// Camera maths as plain functions (no GL): a pinhole camera in OpenCV axes (x right, y down, z forward,
// pixel centres at integer coordinates), its GL projection, and the viewer's interactions: orbit, pan,
// zoom, fly, follow the ego car, view through a frame's camera, and ray picking of frustums.
//
// World frame: the fused scene's (the first camera's OpenCV axes), so "up" is -y.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "recon/prediction.h"

namespace lfg::render {

struct Camera {
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();  // OpenCV camera axes, rigid
  Intrinsics intrinsics;                                       // pixels of a width x height image
  int width = 0, height = 0;
  float near_plane = 0.05f, far_plane = 2000.0f;

  Eigen::Matrix4f world_to_camera() const;
  // GL clip coordinates from camera coordinates: pixel (u, v) = (fx X/Z + cx, fy Y/Z + cy) lands on the
  // centre of GL fragment (u + 0.5, height - v - 0.5); depth maps near..far to NDC -1..1.
  Eigen::Matrix4f projection() const;
  Eigen::Matrix4f view_projection() const { return projection() * world_to_camera(); }
  Eigen::Vector3f position() const { return cam_to_world.topRightCorner<3, 1>(); }
  Eigen::Vector3f forward() const { return cam_to_world.block<3, 1>(0, 2); }
  // Pixel of a world point and its camera depth (z); nullopt behind the camera.
  std::optional<Eigen::Vector3f> project(const Eigen::Vector3f& world) const;
};

// Intrinsics with a vertical field of view for a width x height image, principal point at the centre.
Intrinsics intrinsics_from_fov(float fov_y_deg, int width, int height);
// Rescales intrinsics of a source_width x source_height image to width x height (zooming to cover
// the target when the aspect ratios differ, so the image centre stays put).
Intrinsics rescale_intrinsics(const Intrinsics& k, int source_width, int source_height, int width, int height,
                              bool letterbox = false);

// Camera-to-world looking from EYE towards TARGET, with image "down" as close to DOWN as possible.
Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& down = Eigen::Vector3f::UnitY());

// The orbit (turntable) navigation around a target point.
struct OrbitView {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float azimuth_deg = 0;     // around the up axis; 0 looks along +z (the car's forward direction)
  float elevation_deg = 20;  // above the horizon, clamped to +-89
  float distance = 10;
  float fov_y_deg = 50;
};
Eigen::Matrix4f orbit_pose(const OrbitView& view);
Camera orbit_camera(const OrbitView& view, int width, int height);
OrbitView orbit(OrbitView view, float d_azimuth_deg, float d_elevation_deg);
// Drags the target in the image plane so it follows the cursor moved by (dx, dy) pixels.
OrbitView pan(OrbitView view, float dx_pixels, float dy_pixels, int height);
// Distance divided by FACTOR (> 1 zooms in), kept within [min_distance, max_distance].
OrbitView zoom(OrbitView view, float factor, float min_distance = 0.05f, float max_distance = 1e5f);

struct Ray;
// zoom toward the cursor: the point where RAY (through the cursor pixel) meets the plane through the
// target facing the camera stays under the cursor, as in map and CAD viewers.
OrbitView zoom_toward(OrbitView view, float factor, const Ray& ray);

// A free-flying camera: move along its own axes (metres) and turn by yaw/pitch (degrees), keeping the
// horizon level (no roll).
Eigen::Matrix4f fly(const Eigen::Matrix4f& cam_to_world, const Eigen::Vector3f& move_right_down_forward,
                    float yaw_deg, float pitch_deg);

// A chase camera: BEHIND metres behind and ABOVE metres above the ego camera, looking at a point
// AHEAD metres in front of it.
Eigen::Matrix4f follow_ego(const Eigen::Matrix4f& ego_cam_to_world, float behind = 8, float above = 3,
                           float ahead = 6);

// How a frame of one aspect fills a viewport of another: Cover fills it (the frame's edges cut off),
// Letterbox shows the whole frame and no more (the rest is bars; frame_rect says where the frame is).
enum class FrameFit { Cover, Letterbox };
// Looking through a recorded camera (pose and intrinsics of a source_width x source_height frame) with
// a width x height viewport.
Camera camera_through_frame(const Eigen::Matrix4f& cam_to_world, const Intrinsics& k, int source_width,
                            int source_height, int width, int height, FrameFit fit = FrameFit::Cover);
// Where the frame's image lies in the viewport, in pixel edges (x0, y0, x1, y1).
Eigen::Vector4f frame_rect(int source_width, int source_height, int width, int height, FrameFit fit);

struct Ray {
  Eigen::Vector3f origin, direction;  // direction unit length
};
Ray pixel_ray(const Camera& camera, float u, float v);

// A drawn camera frustum: the pyramid from the camera centre to its image plane at DEPTH.
struct FrustumShape {
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();
  Intrinsics intrinsics;
  int width = 0, height = 0;
  float depth = 0.5f;
  // The image-plane corners in the world: top-left, top-right, bottom-right, bottom-left.
  std::vector<Eigen::Vector3f> corners() const;
};
// Index of the frustum the ray hits first (sides or image plane), or -1.
int pick_frustum(const Ray& ray, const std::vector<FrustumShape>& frustums);
// Distance along the ray to triangle (a, b, c), or nullopt when missed (Moller-Trumbore).
std::optional<float> ray_triangle(const Ray& ray, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c);

}  // namespace lfg::render
