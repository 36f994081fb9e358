#pragma once
// TUM RGB-D trajectory files (the `tum` input of evo): `timestamp tx ty tz qx qy qz qw`, one
// camera-to-world pose per line, unit quaternion with w last, time in seconds.
#include <filesystem>

#include "recon/scene.h"

namespace lfg::splat {

// One line per observed frame (future = false) or per predicted frame (future = true; the latest
// prediction of each frame). Written atomically; returns the number of poses written.
size_t write_tum_trajectory(const std::filesystem::path& path, const Scene4D& scene, bool future);

}  // namespace lfg::splat
