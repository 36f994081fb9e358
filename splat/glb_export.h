#pragma once
// A binary glTF (GLB, via assimp) of the fused scene for general 3D viewers (Blender, three.js,
// Windows 3D Viewer): the static cloud as a point mesh with vertex colours and the cameras as
// wireframe frustums, observed and predicted in separate meshes. glTF is y-up (right, up, back),
// so the OpenCV world (right, down, forward) is turned 180 degrees about x.
#include <filesystem>

#include "recon/scene.h"

namespace lfg::splat {

struct GlbOptions {
  float frustum_depth = 0;  // world units; 0 = 2% of the scene's bounding-box diagonal
};

// Mesh names, in file order; a mesh is left out when it would be empty.
inline constexpr const char* kGlbCloudMesh = "static cloud";
inline constexpr const char* kGlbCamerasMesh = "cameras";
inline constexpr const char* kGlbPredictedCamerasMesh = "predicted cameras";

// Writes atomically; throws lfg::Error naming PATH when assimp cannot export.
void write_glb(const std::filesystem::path& path, const Scene4D& scene, const GlbOptions& options = {});

}  // namespace lfg::splat
