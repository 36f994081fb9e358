// Scene folder round trip and predicted (future) frames.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/scene_io.h"
#include "recon/npz.h"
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

// Issue 31, the highway clip's camera path measured as going back on 99-128 of its 220 steps: those were
// all of scene.npz's cameras, each window's predicted ones among the observed. A straight drive at one
// speed (the highway's, as a dash camera sees it), windows of 3 observed frames sharing one (the
// highway's), each predicting 3 cameras the way the bundled model's head did there: the first behind
// its window's last observed camera, then crawling forward at a third of the speed. The camera path is
// the observed cameras, each frame's from the earliest window that observes it, and goes straight on
// with the truth whatever the predictions say; scene.npz says which rows those are.
TEST(FusionCameraPath, TheObservedCamerasGoStraightOnWhateverThePredictionsSay) {
  test::FixtureScene world;
  world.frames = 16;
  world.drift = 0;
  world.turn_rate = 0;
  const Prediction gt = world.render();
  std::vector<Eigen::Matrix4f> window_to_truth;
  Prediction windows = test::cut_into_windows(gt, {3, 2, 3, 0.01f, 0, 41}, &window_to_truth);
  std::map<int, std::vector<Eigen::Matrix4f>> observed_in;  // per window, its observed cameras by time
  for (const PredictedFrame& f : windows.frames)
    if (!f.is_future) observed_in[f.window].push_back(f.cam_to_world);
  int predicted = 0;
  for (PredictedFrame& f : windows.frames) {
    if (!f.is_future) continue;
    const auto& cams = observed_in[f.window];
    const Eigen::Matrix4f last = cams.back();
    const float step = (last.topRightCorner<3, 1>() - cams[cams.size() - 2].topRightCorner<3, 1>()).norm();
    const int k = f.frame_index - f.predicted_from;  // 1, 2, 3 frames ahead
    Eigen::Matrix4f ahead = Eigen::Matrix4f::Identity();
    ahead(2, 3) = (-0.5f + 0.3f * static_cast<float>(k)) * step;  // along the camera's own viewing axis
    f.cam_to_world = last * ahead;
    update_world_points(f);
    ++predicted;
  }
  ASSERT_GE(predicted, 18);
  const Scene4D scene = fuse_prediction(windows, {});

  // Steps backwards along the end-to-end direction, and the path's length over that distance.
  auto path = [](const std::vector<Eigen::Vector3f>& centres) {
    const Eigen::Vector3f span = centres.back() - centres.front();
    int backward = 0;
    double length = 0;
    for (size_t i = 1; i < centres.size(); ++i) {
      backward += (centres[i] - centres[i - 1]).dot(span) < 0;
      length += (centres[i] - centres[i - 1]).norm();
    }
    return std::pair{backward, length / span.norm()};
  };
  std::vector<Eigen::Vector3f> observed, every;
  for (const SceneCamera& c : scene.cameras) {
    every.push_back(c.cam_to_world.topRightCorner<3, 1>());
    if (!c.is_future) observed.push_back(every.back());
  }
  ASSERT_EQ(observed.size(), 16u);  // each frame once
  const auto [backward, ratio] = path(observed);
  const auto [every_backward, every_ratio] = path(every);
  // Against the truth in metres, through window 0's known similarity (a straight line leaves an
  // Umeyama fit's roll free, so not the ATE).
  const Sim3 to_truth = test::scene_to_truth(scene, window_to_truth);
  double worst = 0;
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future)
      worst = std::max(worst, (to_truth(c.cam_to_world.topRightCorner<3, 1>().cast<double>()) -
                               gt.frames[c.frame_index].cam_to_world.topRightCorner<3, 1>().cast<double>()).norm());
  std::printf("[ camera path ] observed: %d of %zu steps backward, path / end-to-end %.4f, worst %.4f m off the truth; all "
              "%zu cameras by time: %d backward, %.2f\n",
              backward, observed.size() - 1, ratio, worst, every.size(), every_backward, every_ratio);
  EXPECT_EQ(backward, 0);
  EXPECT_LT(ratio, 1.005);
  EXPECT_LT(worst, 0.05);  // metres over a 7.5 m drive
  EXPECT_GE(every_backward, 7);  // the predictions do go back, as on the highway

  const auto dir = test::scratch_dir("fusion_camera_path") / "scene";
  save_scene(scene, dir);
  const NpzArchive npz = read_npz(dir / "scene.npz");
  ASSERT_TRUE(npz.count("camera_is_future"));
  const auto future = npz.at("camera_is_future").values<uint8_t>();
  const auto poses = npz.at("camera_pose").values<float>();
  ASSERT_EQ(future.size(), scene.cameras.size());
  std::vector<Eigen::Vector3f> rows;
  for (size_t i = 0; i < future.size(); ++i) {
    EXPECT_EQ(future[i] != 0, scene.cameras[i].is_future) << "camera " << i;
    if (!future[i]) rows.emplace_back(poses[16 * i + 3], poses[16 * i + 7], poses[16 * i + 11]);
  }
  ASSERT_EQ(rows.size(), observed.size());
  EXPECT_EQ(path(rows).first, 0);
}

TEST(FusionSceneIo, RoundTripKeepsEverything) {
  Scene4D a = fused_with_future();
  a.cameras[1].held_out = true;
  a.sky = cv::Mat(5, 10, CV_8UC4);
  cv::randu(a.sky, cv::Scalar::all(0), cv::Scalar::all(256));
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
  ASSERT_EQ(b.sky.size(), a.sky.size());
  EXPECT_EQ(b.sky.type(), CV_8UC4);
  EXPECT_EQ(cv::norm(a.sky, b.sky, cv::NORM_INF), 0);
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
