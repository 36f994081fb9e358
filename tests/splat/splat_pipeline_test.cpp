// From the synthetic world's ground truth through fusion to splats and every export: the splats
// are sized by the voxel spacing they came from and the exports describe the clip's frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "recon/fusion/fuse.h"
#include "recon/synth/world.h"
#include "splat/export_all.h"
#include "splat/init_from_scene.h"
#include "splat/ply_3dgs.h"
#include "tests/common/test_support.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

TEST(SplatPipeline, SyntheticClipFusesIntoSplatsAndExports) {
  SynthOptions synth;
  synth.seed = 3;
  synth.frames = 6;
  synth.width = 160, synth.height = 96;
  const SynthClip clip = render_synthetic_clip(synth);
  const Scene4D scene = fusion::fuse_prediction(clip.gt, fusion::FuseOptions{});
  ASSERT_FALSE(scene.static_cloud.empty());
  ASSERT_GT(scene.voxel_size, 0);

  const GaussianScene splats = init_from_scene(scene);
  ASSERT_EQ(splats.static_gaussians.size(), scene.static_cloud.size());
  ASSERT_EQ(splats.objects.size(), scene.instances.size());
  // Voxel-fused surface points lie one voxel apart where pixels are denser than voxels and further
  // apart on far surfaces, so the median splat is one to two voxels (1.54 for this clip); every
  // splat is within the clamps.
  std::vector<float> sizes;
  for (const Gaussian& g : splats.static_gaussians) {
    ASSERT_GE(g.scale.x(), 0.1f * scene.voxel_size * 0.999f);
    ASSERT_LE(g.scale.x(), 3.0f * scene.voxel_size * 1.001f);
    sizes.push_back(g.scale.x());
  }
  std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
  const float median = sizes[sizes.size() / 2];
  RecordProperty("median_splat_size_in_voxels", std::to_string(median / scene.voxel_size));
  RecordProperty("moving_objects", static_cast<int>(splats.objects.size()));
  EXPECT_GT(median, 0.7f * scene.voxel_size);
  EXPECT_LT(median, 2.5f * scene.voxel_size);

  const fs::path dir = test::scratch_dir("pipeline");
  ExportOptions options;
  options.sh_degree = 0;  // keeps the sequence small
  export_all(scene, splats, dir, options);
  EXPECT_EQ(read_3dgs_ply(dir / "splats_static.ply").gaussians.size(), scene.static_cloud.size());
  size_t poses = 0;
  std::ifstream tum(dir / "trajectory_observed.txt");
  for (std::string line; std::getline(tum, line);) poses += !line.empty() && line[0] != '#';
  EXPECT_EQ(poses, static_cast<size_t>(synth.frames));
  for (int f = 0; f < synth.frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", f);
    EXPECT_TRUE(fs::exists(dir / "colmap" / "images" / name)) << name;
  }
  EXPECT_EQ(fs::exists(dir / "splats_sequence" / "frame_0000.ply"), !splats.objects.empty());
}

}  // namespace
}  // namespace lfg::splat
