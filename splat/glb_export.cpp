#include "splat/glb_export.h"

#include <assimp/scene.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <memory>
#include <string>
#include <vector>

#include "recon/atomic_file.h"
#include "recon/error.h"

namespace lfg::splat {
namespace {

aiVector3D to_gltf(const Eigen::Vector3f& p) { return {p.x(), -p.y(), -p.z()}; }

// A mesh of lines (two indices per face), or of points when there are no indices (non-indexed
// glTF points: assimp's exporter takes 12x longer with one face per point), one colour per vertex.
aiMesh* make_mesh(const char* name, const std::vector<aiVector3D>& vertices, const std::vector<aiColor4D>& colors,
                  const std::vector<unsigned>& indices) {
  constexpr unsigned per_face = 2;
  auto* mesh = new aiMesh;
  mesh->mName = name;
  mesh->mMaterialIndex = 0;
  mesh->mPrimitiveTypes = indices.empty() ? aiPrimitiveType_POINT : aiPrimitiveType_LINE;
  mesh->mNumVertices = static_cast<unsigned>(vertices.size());
  mesh->mVertices = new aiVector3D[vertices.size()];
  std::copy(vertices.begin(), vertices.end(), mesh->mVertices);
  mesh->mColors[0] = new aiColor4D[colors.size()];
  std::copy(colors.begin(), colors.end(), mesh->mColors[0]);
  mesh->mNumFaces = static_cast<unsigned>(indices.size() / per_face);
  if (mesh->mNumFaces == 0) return mesh;
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    mesh->mFaces[f].mNumIndices = per_face;
    mesh->mFaces[f].mIndices = new unsigned[per_face];
    std::copy_n(&indices[f * per_face], per_face, mesh->mFaces[f].mIndices);
  }
  return mesh;
}

aiMesh* cloud_mesh(const PointCloud& cloud) {
  std::vector<aiVector3D> vertices(cloud.size());
  std::vector<aiColor4D> colors(cloud.size(), aiColor4D(1, 1, 1, 1));
  for (size_t i = 0; i < cloud.size(); ++i) {
    vertices[i] = to_gltf(cloud.position[i]);
    if (!cloud.color.empty())
      colors[i] = aiColor4D(cloud.color[i][0] / 255.0f, cloud.color[i][1] / 255.0f, cloud.color[i][2] / 255.0f, 1);
  }
  return make_mesh(kGlbCloudMesh, vertices, colors, {});
}

// Apex at the optical centre, base at the image corners at depth `depth`: 8 lines per camera.
aiMesh* frustum_mesh(const char* name, const std::vector<const SceneCamera*>& cameras, float depth,
                     const aiColor4D& color) {
  std::vector<aiVector3D> vertices;
  std::vector<unsigned> indices;
  for (const SceneCamera* camera : cameras) {
    Intrinsics k = camera->intrinsics;
    float w = camera->width > 0 ? static_cast<float>(camera->width) : 2 * k.cx;
    float h = camera->height > 0 ? static_cast<float>(camera->height) : 2 * k.cy;
    if (!k.valid() || w <= 0 || h <= 0) {  // unknown: a 53-degree square frustum
      k = {1, 1, 0.5f, 0.5f};
      w = h = 1;
    }
    const float u[4] = {0, w, w, 0}, v[4] = {0, 0, h, h};
    const Eigen::Matrix3f r = camera->cam_to_world.topLeftCorner<3, 3>();
    const Eigen::Vector3f centre = camera->cam_to_world.topRightCorner<3, 1>();
    const auto base = static_cast<unsigned>(vertices.size());
    vertices.push_back(to_gltf(centre));
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3f corner((u[c] - k.cx) / k.fx * depth, (v[c] - k.cy) / k.fy * depth, depth);
      vertices.push_back(to_gltf(r * corner + centre));
    }
    for (unsigned c = 0; c < 4; ++c) {
      indices.insert(indices.end(), {base, base + 1 + c});                  // apex to corner
      indices.insert(indices.end(), {base + 1 + c, base + 1 + (c + 1) % 4});  // rim
    }
  }
  return make_mesh(name, vertices, std::vector<aiColor4D>(vertices.size(), color), indices);
}

float auto_frustum_depth(const Scene4D& scene) {
  Eigen::AlignedBox3f box;
  for (const auto& p : scene.static_cloud.position) box.extend(p);
  for (const auto& c : scene.cameras) box.extend(Eigen::Vector3f(c.cam_to_world.topRightCorner<3, 1>()));
  const float diagonal = box.isEmpty() ? 0.0f : box.diagonal().norm();
  return diagonal > 0 ? 0.02f * diagonal : 0.1f;
}

}  // namespace

void write_glb(const std::filesystem::path& path, const Scene4D& scene, const GlbOptions& options) {
  std::vector<const SceneCamera*> observed, predicted;
  for (const auto& camera : scene.cameras) (camera.is_future ? predicted : observed).push_back(&camera);
  const float depth = options.frustum_depth > 0 ? options.frustum_depth : auto_frustum_depth(scene);

  std::vector<aiMesh*> meshes;
  if (!scene.static_cloud.empty()) meshes.push_back(cloud_mesh(scene.static_cloud));
  if (!observed.empty()) meshes.push_back(frustum_mesh(kGlbCamerasMesh, observed, depth, aiColor4D(0.1f, 0.8f, 0.2f, 1)));
  if (!predicted.empty())
    meshes.push_back(frustum_mesh(kGlbPredictedCamerasMesh, predicted, depth, aiColor4D(1.0f, 0.5f, 0.0f, 1)));
  if (meshes.empty()) throw file_error(path.string(), "nothing to export: the scene has no points and no cameras");

  auto out = std::make_unique<aiScene>();  // owns everything below (aiScene's destructor frees it)
  out->mNumMaterials = 1;
  out->mMaterials = new aiMaterial*[1]{new aiMaterial};
  out->mNumMeshes = static_cast<unsigned>(meshes.size());
  out->mMeshes = new aiMesh*[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), out->mMeshes);
  // One node per mesh: the glTF exporter merges the meshes of one node into one multi-primitive mesh.
  out->mRootNode = new aiNode("lfg4d scene");
  out->mRootNode->mNumChildren = out->mNumMeshes;
  out->mRootNode->mChildren = new aiNode*[out->mNumMeshes];
  for (unsigned i = 0; i < out->mNumMeshes; ++i) {
    auto* node = new aiNode(meshes[i]->mName.C_Str());
    node->mParent = out->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{i};
    out->mRootNode->mChildren[i] = node;
  }

  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(out.get(), "glb2");
  if (!blob) throw file_error(path.string(), std::string("GLB export failed: ") + exporter.GetErrorString());
  write_file_atomic(path, std::string(static_cast<const char*>(blob->data), blob->size));
}

}  // namespace lfg::splat
