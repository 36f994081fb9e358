// Hostile prediction files (issue 17): sizes, frame numbers and small arrays a reader indexes with.
#include <gtest/gtest.h>

#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "tests/common/test_support.h"

using namespace lfg;
using lfg::test::expect_file_error;

namespace {

// A valid one-frame prediction of width x height, to which a test adds or replaces arrays.
NpzWriter one_frame(int64_t width, int64_t height) {
  NpzWriter w;
  std::vector<float> pose(16, 0);
  for (int i = 0; i < 4; ++i) pose[i * 5] = 1;
  w.add<float>("camera_poses", {1, 4, 4}, pose);
  w.add<float>("local_points", {1, height, width, 3}, std::vector<float>(static_cast<size_t>(width * height * 3), 1));
  return w;
}

}  // namespace

TEST(PredictionHostile, ZeroSizedFramesAreRefused) {
  // 0x0 maps divided by zero in `figure` (SIGFPE) and tripped OpenCV assertions elsewhere.
  const auto path = test::scratch_dir("prediction_hostile_empty") / "p.npz";
  one_frame(0, 0).write(path);
  const std::string m = expect_file_error([&] { load_prediction(path); }, path.string());
  EXPECT_NE(m.find("0x0 pixels"), std::string::npos) << m;
}

TEST(PredictionHostile, EmptyFormatVersionIsNamed) {
  // Was "vector::_M_range_check", naming no file.
  const auto path = test::scratch_dir("prediction_hostile_version") / "p.npz";
  NpzWriter w = one_frame(2, 2);
  w.add<int32_t>("format_version", {0}, std::vector<int32_t>{});
  w.write(path);
  expect_file_error([&] { load_prediction(path); }, path.string());
}

TEST(PredictionHostile, FrameNumbersOutOfRangeAreRefused) {
  // A window of 2^31 - 1 overflowed num_windows(); 1e300 converted to int is undefined.
  for (const double bad : {2147483647.0, 1e300, -5.0, 2.5}) {
    SCOPED_TRACE(bad);
    const auto path = test::scratch_dir("prediction_hostile_window") / "p.npz";
    NpzWriter w = one_frame(2, 2);
    w.add<double>("window", {1}, std::vector<double>{bad});
    w.write(path);
    const std::string m = expect_file_error([&] { load_prediction(path); }, path.string());
    EXPECT_NE(m.find("window holds"), std::string::npos) << m;
  }
}

TEST(PredictionHostile, MetaOfTheWrongTypeIsIgnoredNotThrown) {
  // nlohmann threw type_error.302 (a library message) for "observed": "three".
  const auto path = test::scratch_dir("prediction_hostile_meta") / "p.npz";
  NpzWriter w = one_frame(2, 2);
  w.add_string("meta", R"({"observed": "three", "future": -4, "model": 7})");
  w.write(path);
  const Prediction p = load_prediction(path);
  EXPECT_EQ(p.observed, 1);  // no usable meta: every frame counts as observed
  EXPECT_EQ(p.future, 0);
  EXPECT_EQ(p.model, "");
}
