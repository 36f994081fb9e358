#pragma once
// Where `lfg4d render --video` looks from over the clip's time (docs/rendering.md, "Videos"):
//   follow[:BEHIND,ABOVE,AHEAD]  the viewer's chase camera: BEHIND behind and ABOVE above the ego camera at
//                                t, looking at a point AHEAD in front of it (default 0.15x,0.05x,0.1x)
//   orbit[:EL,DIST[,TURNS]]      circling the ego camera at t, TURNS times over the video (default
//                                25,1.5x,1), elevation EL degrees above the horizon
//   FILE.json                    keyframes at timeline times, interpolated (centre linearly, rotation by
//                                slerp), held before the first and after the last:
//     {"fov_y_deg": 60, "keyframes": [{"time": 0.0, "eye": [x, y, z], "target": [x, y, z]},
//                                     {"time": 4.5, "cam_to_world": [[...], [...], [...], [0, 0, 0, 1]]}]}
// Distances are in scene units, or Kx: K times the scene's size (render/scene_scale.h), as for
// `--camera orbit:`. The ego camera is interpolated between the observed frames, so the camera moves
// smoothly at any video frame rate. Plain maths, no GL.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "recon/scene.h"
#include "render/camera.h"

namespace lfg::render {

struct CameraKeyframe {
  double time = 0;
  Eigen::Matrix4f cam_to_world = Eigen::Matrix4f::Identity();
};

struct CameraPath {
  enum class Kind { Follow, Orbit, Keyframes } kind = Kind::Follow;
  float behind = 0, above = 0, ahead = 0;               // follow, scene units
  float elevation_deg = 25, distance = 0, turns = 1;    // orbit
  std::vector<CameraKeyframe> keyframes;                // by time
  float fov_y_deg = 60;
};

// Throws lfg::Error naming the spec (or the file) when it is malformed.
CameraPath parse_camera_path(const std::string& spec, const Scene4D& scene);

// The camera at timeline time T, U in [0, 1] through the video (the orbit's angle), for a WIDTH x HEIGHT image.
Camera path_camera(const CameraPath& path, const Scene4D& scene, double t, double u, int width, int height);

// The observed ego camera's pose at T, interpolated between the frames that bracket it (held
// outside them); the identity for a scene without observed cameras.
Eigen::Matrix4f ego_pose_at(const Scene4D& scene, double t);

// The clip's timeline: the first and last observed frame's times (0, 0 without cameras).
std::pair<double, double> timeline_span(const Scene4D& scene);

}  // namespace lfg::render
