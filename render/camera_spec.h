#pragma once
// Where `lfg4d render --camera` looks from: "frame:K" (through frame K's camera), "orbit:AZ,EL,DIST"
// (degrees, degrees, metres around the ego camera at the render time), or a camera JSON file:
//   {"cam_to_world": [[r00,r01,r02,tx],[r10,...],[r20,...],[0,0,0,1]],   OpenCV axes, world frame
//    "fx": .., "fy": .., "cx": .., "cy": .., "width": W, "height": H}     intrinsics of a W x H image
//   or {"orbit": {"target": [x,y,z], "azimuth_deg": .., "elevation_deg": .., "distance": ..,
//                 "fov_y_deg": 50}}
// Intrinsics are rescaled to the output size (covering it when the aspect ratio differs).
#include <filesystem>
#include <string>

#include "recon/scene.h"
#include "render/camera.h"

namespace lfg::render {

struct CameraChoice {
  Camera camera;
  double time = 0;            // the frame's time for frame:K, else the time asked for
  int frame_camera = -1;      // index into scene.cameras for frame:K
};

// Throws lfg::Error for a malformed spec, an unknown frame or an unreadable file.
CameraChoice parse_camera_spec(const std::string& spec, const Scene4D& scene, double time, int width, int height);

// Reads a camera JSON file (format above).
Camera read_camera_json(const std::filesystem::path& path, const Scene4D& scene, double time, int width, int height);

}  // namespace lfg::render
