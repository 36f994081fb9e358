#pragma once
// The static splats as a binary glTF 2.0 file with Khronos' KHR_gaussian_splatting extension: one
// point primitive whose attributes are POSITION, KHR_gaussian_splatting:ROTATION (unit quaternion,
// x y z w), :SCALE (standard deviations, linear), :OPACITY ([0, 1]), :SH_DEGREE_0_COEF_0 (the SH DC
// coefficient) and COLOR_0 (colour and opacity as bytes, for viewers without the extension, which
// show a point cloud). Kernel "ellipse", colour space "srgb_rec709_display". As in scene.glb, the
// fused world (OpenCV: right, down, forward) is turned 180 degrees about x into glTF's y-up axes, so
// the two files line up in a viewer.
#include <filesystem>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

// Writes atomically; throws lfg::Error naming PATH.
void write_gltf_splats(const std::filesystem::path& path, const std::vector<Gaussian>& gaussians);

// Reads the first KHR_gaussian_splatting primitive of a GLB written as above (float attributes),
// back in the fused world's axes. Throws lfg::Error naming PATH.
std::vector<Gaussian> read_gltf_splats(const std::filesystem::path& path);

}  // namespace lfg::splat
