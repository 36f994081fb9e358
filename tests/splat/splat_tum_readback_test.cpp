// The TUM trajectory lfg4d exports reads back through the whole-clip ground-truth reader: same format
// detected, every observed camera matched by time to its own pose, and scored against itself it gives 0.
#include <gtest/gtest.h>

#include "recon/metrics/clip_trajectory.h"
#include "recon/metrics/scene_eval.h"
#include "recon/metrics/trajectory_io.h"
#include "splat/tum_export.h"
#include "tests/common/test_support.h"
#include "tests/splat/splat_test_scene.h"

namespace lfg::splat {

TEST(SplatTumReadback, ExportedTrajectoryIsGroundTruthForItsOwnScene) {
  const Scene4D scene = test::small_scene();
  const auto path = test::scratch_dir("tum_readback") / "trajectory_observed.txt";
  ASSERT_EQ(write_tum_trajectory(path, scene, false), 4u);
  const metrics::GroundTruth truth = metrics::load_ground_truth(path);
  ASSERT_EQ(truth.format, metrics::TruthFormat::Tum);
  const std::vector<metrics::TrajectoryFrame> frames = metrics::scene_trajectory(scene);
  ASSERT_EQ(frames.size(), 4u);  // frame 3 is observed by two windows: once
  const std::vector<Eigen::Matrix4d> matched = metrics::match_ground_truth(truth, frames);
  for (size_t k = 0; k < frames.size(); ++k)  // the file holds floats
    EXPECT_LT((matched[k] - frames[k].cam_to_world).cwiseAbs().maxCoeff(), 1e-6) << "frame " << k;
  const metrics::SceneEvalReport r = metrics::evaluate_whole_clip(frames, truth, "scene", "scene", nullptr);
  EXPECT_LT(r.prediction.trajectory.ate, 1e-6);
  EXPECT_LT(r.prediction.trajectory.rpe_rot_deg, 1e-3);
  EXPECT_NEAR(r.prediction.motion.path_length, r.truth.path_length, 1e-6);
}

}  // namespace lfg::splat
