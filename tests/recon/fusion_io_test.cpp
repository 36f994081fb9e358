// Scene folder round trip and predicted (future) frames.
#include <gtest/gtest.h>

#include <fstream>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/scene_io.h"
#include "tests/common/test_support.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

Scene4D fused_with_future(std::vector<Eigen::Matrix4f>* truth = nullptr) {
  const test::FixtureScene world;
  // Windows of 6 observed frames, each followed by 2 "predicted" frames (exact: a perfect prediction).
  const Prediction windows = test::cut_into_windows(world.render(), {6, 4, 2, 0, 0, 31}, truth);
  return fuse_prediction(windows, {});
}

TEST(FusionFuture, PredictedFramesAreFusedApartAndMarked) {
  const test::FixtureScene world;
  std::vector<Eigen::Matrix4f> truth;
  const Scene4D scene = fused_with_future(&truth);
  size_t future_cameras = 0;
  for (const auto& c : scene.cameras)
    if (c.is_future) {
      ++future_cameras;
      EXPECT_EQ(c.predicted_from, c.window * 4 + 5) << "frame " << c.frame_index;
      EXPECT_GT(c.frame_index, c.predicted_from);
    }
  EXPECT_EQ(future_cameras, 4u);  // windows 0 and 1 have 2 future frames each; window 2 ends the clip
  ASSERT_GT(scene.predicted_cloud.size(), 1000u);
  // A perfect prediction lies on the true static surfaces.
  const Sim3 to_truth = test::scene_to_truth(scene, truth);
  double mean = 0;
  for (const auto& p : scene.predicted_cloud.position) mean += world.static_surface_distance(to_truth(p.cast<double>()).cast<float>());
  mean /= scene.predicted_cloud.size();
  EXPECT_LT(mean, 1e-3);
  size_t future_dynamic = 0;
  for (const auto& d : scene.dynamic_frames)
    if (d.is_future) {
      ++future_dynamic;
      EXPECT_GE(d.predicted_from, 0);
      // Predicted moving points are matched to the tracked objects.
      size_t assigned = 0;
      for (int id : d.instance) assigned += id >= 0;
      EXPECT_GT(assigned, d.instance.size() / 2) << "frame " << d.frame_index;
    }
  EXPECT_EQ(future_dynamic, 4u);
}

TEST(FusionSceneIo, RoundTripKeepsEverything) {
  Scene4D a = fused_with_future();
  a.cameras[1].held_out = true;
  const auto dir = test::scratch_dir("fusion_scene_io") / "scene";
  save_scene(a, dir);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  const Scene4D b = load_scene(dir);
  size_t predicted_poses = 0;
  for (const auto& inst : a.instances) predicted_poses += inst.predicted.size();
  EXPECT_GT(predicted_poses, 0u);  // the moving boxes are seen in predicted frames too
  EXPECT_EQ(b.voxel_size, a.voxel_size);
  EXPECT_EQ(b.has_semantics, a.has_semantics);
  EXPECT_EQ(b.has_motion, a.has_motion);
  ASSERT_EQ(b.static_cloud.size(), a.static_cloud.size());
  for (size_t i = 0; i < a.static_cloud.size(); i += 97) {
    EXPECT_EQ(b.static_cloud.position[i], a.static_cloud.position[i]);
    EXPECT_EQ(b.static_cloud.color[i], a.static_cloud.color[i]);
    EXPECT_EQ(b.static_cloud.label[i], a.static_cloud.label[i]);
    EXPECT_EQ(b.static_cloud.frame_count[i], a.static_cloud.frame_count[i]);
  }
  EXPECT_EQ(b.predicted_cloud.size(), a.predicted_cloud.size());
  ASSERT_EQ(b.cameras.size(), a.cameras.size());
  for (size_t i = 0; i < a.cameras.size(); ++i) {
    EXPECT_EQ(b.cameras[i].cam_to_world, a.cameras[i].cam_to_world);
    EXPECT_EQ(b.cameras[i].is_future, a.cameras[i].is_future);
    EXPECT_EQ(b.cameras[i].predicted_from, a.cameras[i].predicted_from);
    EXPECT_EQ(b.cameras[i].held_out, a.cameras[i].held_out);
    EXPECT_EQ(b.cameras[i].intrinsics.fx, a.cameras[i].intrinsics.fx);
    ASSERT_EQ(b.cameras[i].image.empty(), a.cameras[i].image.empty());
    if (!a.cameras[i].image.empty()) EXPECT_EQ(cv::norm(a.cameras[i].image, b.cameras[i].image, cv::NORM_INF), 0);
  }
  ASSERT_EQ(b.instances.size(), a.instances.size());
  for (size_t i = 0; i < a.instances.size(); ++i) {
    EXPECT_EQ(b.instances[i].points.size(), a.instances[i].points.size());
    EXPECT_EQ(b.instances[i].object_to_world, a.instances[i].object_to_world);
    EXPECT_EQ(b.instances[i].times, a.instances[i].times);
    EXPECT_EQ(b.instances[i].label, a.instances[i].label);
    ASSERT_EQ(b.instances[i].predicted.size(), a.instances[i].predicted.size());
    for (size_t k = 0; k < a.instances[i].predicted.size(); ++k) {
      const PredictedPose &pa = a.instances[i].predicted[k], &pb = b.instances[i].predicted[k];
      EXPECT_EQ(pb.time, pa.time);
      EXPECT_EQ(pb.frame_index, pa.frame_index);
      EXPECT_EQ(pb.predicted_from, pa.predicted_from);
      EXPECT_EQ(pb.object_to_world, pa.object_to_world);
    }
  }
  ASSERT_EQ(b.dynamic_frames.size(), a.dynamic_frames.size());
  for (size_t i = 0; i < a.dynamic_frames.size(); ++i) {
    EXPECT_EQ(b.dynamic_frames[i].instance, a.dynamic_frames[i].instance);
    EXPECT_EQ(b.dynamic_frames[i].is_future, a.dynamic_frames[i].is_future);
    EXPECT_EQ(b.dynamic_frames[i].points.position, a.dynamic_frames[i].points.position);
  }
  ASSERT_EQ(b.windows.size(), a.windows.size());
  EXPECT_EQ(b.windows[2].window_to_world, a.windows[2].window_to_world);
  EXPECT_EQ(b.windows[2].correspondences, a.windows[2].correspondences);
}

TEST(FusionSceneIo, RefusesAnotherVersionAndMissingFolders) {
  const auto dir = test::scratch_dir("fusion_scene_version");
  EXPECT_THROW(
      {
        try {
          load_scene(dir);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("scene.json: not found"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  std::ofstream(dir / "scene.json") << R"({"format": "lfg4d-scene", "version": 99})";
  try {
    load_scene(dir);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("version 99 is not supported"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfg::fusion
