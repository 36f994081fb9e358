// The GLB export loads back through assimp with the expected meshes, vertices and axes.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>

#include "recon/error.h"
#include "splat/glb_export.h"
#include "tests/common/test_support.h"
#include "tests/splat/splat_test_scene.h"

namespace lfg::splat {
namespace {

const aiMesh* mesh_named(const aiScene* scene, const char* name) {
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    if (std::string(scene->mMeshes[i]->mName.C_Str()) == name) return scene->mMeshes[i];
  return nullptr;
}

TEST(SplatGlb, LoadsBackWithCloudAndFrustums) {
  const Scene4D scene = test::small_scene();
  const auto path = test::scratch_dir("glb") / "scene.glb";
  write_glb(path, scene, {0.5f});
  Assimp::Importer importer;
  const aiScene* loaded = importer.ReadFile(path.string(), 0);
  ASSERT_NE(loaded, nullptr) << importer.GetErrorString();
  EXPECT_EQ(loaded->mNumMeshes, 3u);

  const aiMesh* cloud = mesh_named(loaded, kGlbCloudMesh);
  ASSERT_NE(cloud, nullptr);
  EXPECT_EQ(cloud->mPrimitiveTypes, static_cast<unsigned>(aiPrimitiveType_POINT));
  ASSERT_EQ(cloud->mNumVertices, scene.static_cloud.size());
  ASSERT_TRUE(cloud->HasVertexColors(0));
  const size_t i = 57;  // any point: y and z flipped into glTF's y-up frame, colour kept
  const Eigen::Vector3f p = scene.static_cloud.position[i];
  EXPECT_NEAR(cloud->mVertices[i].x, p.x(), 1e-6f);
  EXPECT_NEAR(cloud->mVertices[i].y, -p.y(), 1e-6f);
  EXPECT_NEAR(cloud->mVertices[i].z, -p.z(), 1e-6f);
  EXPECT_NEAR(cloud->mColors[0][i].g, scene.static_cloud.color[i][1] / 255.0f, 1e-6f);

  const aiMesh* cameras = mesh_named(loaded, kGlbCamerasMesh);
  const aiMesh* predicted = mesh_named(loaded, kGlbPredictedCamerasMesh);
  ASSERT_NE(cameras, nullptr);
  ASSERT_NE(predicted, nullptr);
  EXPECT_EQ(cameras->mPrimitiveTypes, static_cast<unsigned>(aiPrimitiveType_LINE));
  EXPECT_EQ(cameras->mNumFaces, 5u * 8);  // 5 observed camera entries (one frame seen twice), 8 edges each
  EXPECT_EQ(predicted->mNumFaces, 2u * 8);
  // The first frustum's apex is the first camera's centre; its first corner lies at depth 0.5.
  const Eigen::Matrix4f pose = scene.cameras[0].cam_to_world;
  const Eigen::Vector3f apex = pose.topRightCorner<3, 1>();
  EXPECT_NEAR(cameras->mVertices[0].x, apex.x(), 1e-5f);
  EXPECT_NEAR(cameras->mVertices[0].z, -apex.z(), 1e-5f);
  const Intrinsics& k = scene.cameras[0].intrinsics;
  const Eigen::Vector3f corner =
      pose.topLeftCorner<3, 3>() * Eigen::Vector3f(-k.cx / k.fx * 0.5f, -k.cy / k.fy * 0.5f, 0.5f) + apex;
  EXPECT_NEAR(cameras->mVertices[1].y, -corner.y(), 1e-5f);
  EXPECT_NEAR(cameras->mVertices[1].z, -corner.z(), 1e-5f);
}

TEST(SplatGlb, EmptySceneIsANamedError) {
  const auto path = test::scratch_dir("glb_empty") / "scene.glb";
  EXPECT_THROW(write_glb(path, Scene4D{}), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace lfg::splat
