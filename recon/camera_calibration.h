#pragma once
// A real camera's pinhole intrinsics, for clips whose camera is known: `--intrinsics fx,fy,cx,cy`, or
// a KITTI-style calib.txt (a 3x4 projection matrix per line, optionally labelled "P0:") beside a
// folder of frames. Pixel centres at 0..W-1, as OpenCV's calibration writes them.
#include <filesystem>
#include <string>

#include "recon/prediction.h"

namespace lfg {

// "fx,fy,cx,cy" in source pixels; throws lfg::Error saying what is wrong.
Intrinsics parse_intrinsics(const std::string& text);

// The first projection matrix of a calib file: fx = P[0][0], fy = P[1][1], cx = P[0][2], cy = P[1][2].
// Throws lfg::Error naming the file when it holds no 12 numbers on its first line.
Intrinsics read_projection_calib(const std::filesystem::path& file);

// calib.txt in a folder of frames or in its parent (the KITTI odometry layout), or an empty path.
std::filesystem::path find_calib_beside(const std::filesystem::path& folder);

}  // namespace lfg
