// Bad input: a clear error or warning, and nothing half-written.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

std::string error_of(const Prediction& p, const FuseOptions& o = {}) {
  try {
    fuse_prediction(p, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FusionBadInput, EmptyPredictionIsAnError) {
  Prediction p;
  EXPECT_TRUE(contains(error_of(p), "holds no frames")) << error_of(p);
}

TEST(FusionBadInput, InconsistentMapsNameTheFrame) {
  Prediction p = test::FixtureScene().render();
  p.frames[3].confidence.resize(10);
  const std::string e = error_of(p);
  EXPECT_TRUE(contains(e, "frame 3 of window 0: confidence has 10 values")) << e;
}

TEST(FusionBadInput, AllNanFramesAreCountedAndReported) {
  Prediction p = test::FixtureScene().render();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::fill(p.frames[5].local_points.begin(), p.frames[5].local_points.end(), nan);
  update_world_points(p.frames[5]);
  FuseReport report;
  const Scene4D scene = fuse_prediction(p, {}, &report);
  EXPECT_EQ(report.observed.non_finite, p.pixels());
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_TRUE(contains(report.warnings[0], "frame 5 of window 0: no usable pixel")) << report.warnings[0];
  EXPECT_GT(scene.static_cloud.size(), 1000u);

  for (auto& f : p.frames) {
    std::fill(f.local_points.begin(), f.local_points.end(), nan);
    update_world_points(f);
  }
  EXPECT_TRUE(contains(error_of(p), "no usable pixel")) << error_of(p);
}

TEST(FusionBadInput, WindowWithoutOverlapIsAnErrorUnlessGapsAreAllowed) {
  const Prediction gt = test::FixtureScene().render();
  const Prediction p = test::cut_into_windows(gt, {6, 6, 0, 0, 0, 41});  // frames 0..5 and 6..11: nothing shared
  const std::string e = error_of(p);
  EXPECT_TRUE(contains(e, "window 1 (frames 6..11) shares no frame with window 0 (frames 0..5)")) << e;
  EXPECT_TRUE(contains(e, "--allow-gaps")) << e;

  FuseOptions o;
  o.chain.allow_gaps = true;
  FuseReport report;
  const Scene4D scene = fuse_prediction(p, o, &report);
  EXPECT_EQ(report.segments, 2);
  EXPECT_EQ(scene.windows[1].segment, 1);
  EXPECT_EQ(scene.windows[1].correspondences, 0);
  EXPECT_TRUE(std::isnan(scene.windows[1].residual));
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_TRUE(contains(report.warnings[0], "started segment 1")) << report.warnings[0];
  // The new segment continues from the previous camera: frame 6 sits where frame 5 was.
  Eigen::Vector3f c5 = Eigen::Vector3f::Zero(), c6 = Eigen::Vector3f::Constant(1e9f);
  for (const auto& c : scene.cameras) {
    if (c.frame_index == 5) c5 = c.cam_to_world.topRightCorner<3, 1>();
    if (c.frame_index == 6) c6 = c.cam_to_world.topRightCorner<3, 1>();
  }
  EXPECT_LT((c5 - c6).norm(), 1e-4f);
}

TEST(FusionBadInput, PredictedOverlapIsUsedWithAWarning) {
  const Prediction gt = test::FixtureScene().render();
  // Window 0 observes 0..5 and predicts 6..7, window 1 observes 6..11: chained on the predictions.
  const Prediction p = test::cut_into_windows(gt, {6, 6, 2, 0, 0, 43});
  FuseReport report;
  const Scene4D scene = fuse_prediction(p, {}, &report);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_TRUE(contains(report.warnings[0], "chained on that window's predicted frames")) << report.warnings[0];
  EXPECT_GT(scene.windows[1].correspondences, 1000);
  EXPECT_EQ(report.segments, 1);
}

TEST(FusionBadInput, PredictionOfAnotherVersionIsRefusedByTheCommandLine) {
  const auto dir = test::scratch_dir("fusion_bad_version");
  Prediction p = test::FixtureScene().render();
  p.frames.resize(2);
  save_prediction(p, dir / "good.npz");
  // The same arrays with format_version 2.
  NpzArchive npz = read_npz(dir / "good.npz");
  NpzWriter w;
  for (auto& [name, array] : npz)
    if (name != "format_version") w.add(name, array);
  w.add<int32_t>("format_version", {}, std::vector<int32_t>{2});
  w.write(dir / "v2.npz");
  try {
    load_prediction(dir / "v2.npz");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "prediction format version 2 is not supported")) << e.what();
  }
  const auto binary = test::lfg4d_binary();
  LFG_REQUIRE_FILE(binary);
  std::string out;
  const int rc = test::run_command(binary.string() + " fuse --pred " + (dir / "v2.npz").string() + " --out " +
                                       (dir / "scene").string() + " 2>&1",
                                   &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_TRUE(contains(out, "version 2")) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "scene" / "scene.json"));
}

}  // namespace
}  // namespace lfg::fusion
