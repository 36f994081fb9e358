#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "recon/npz.h"
#include "recon/prediction_frames.h"
#include "recon/prediction_io.h"
#include "recon/semantics.h"
#include "tests/common/test_support.h"

using namespace lfg;

namespace {

// Two windows of 2 observed + 1 future frame at 4x3 pixels, every field filled with distinct values.
Prediction small_prediction() {
  Prediction p;
  p.width = 4;
  p.height = 3;
  p.observed = 2;
  p.future = 1;
  p.model = "test-model";
  for (int w = 0; w < 2; ++w)
    for (int i = 0; i < 3; ++i) {
      PredictedFrame f;
      f.window = w;
      f.frame_index = w + i;
      f.time = 0.1 * f.frame_index;
      f.is_future = i == 2;
      f.predicted_from = f.is_future ? w + 1 : -1;
      f.cam_to_world.topRightCorner<3, 1>() = Eigen::Vector3f(0, 0, static_cast<float>(f.frame_index));
      f.intrinsics = {3, 3, 2, 1.5f};
      for (size_t px = 0; px < p.pixels(); ++px) {
        f.local_points.insert(f.local_points.end(), {0.1f * px, -0.2f, 1.0f + px});
        f.confidence.push_back(px / 12.0f);
        f.motion.push_back(px % 2 ? 0.9f : 0.1f);
        for (int c = 0; c < kNumClasses; ++c) f.semantics.push_back(c == static_cast<int>(px % kNumClasses) ? 0.7f : 0.05f);
        f.image.insert(f.image.end(), {static_cast<uint8_t>(px), 10, 20});
      }
      update_world_points(f);
      p.frames.push_back(f);
    }
  return p;
}

}  // namespace

// Every stored field of two frames agrees (a written frame and the one read back).
void expect_same_frame(const PredictedFrame& a, const PredictedFrame& b) {
  EXPECT_EQ(a.window, b.window);
  EXPECT_EQ(a.frame_index, b.frame_index);
  EXPECT_DOUBLE_EQ(a.time, b.time);
  EXPECT_EQ(a.is_future, b.is_future);
  EXPECT_EQ(a.predicted_from, b.predicted_from);
  EXPECT_TRUE(a.cam_to_world.isApprox(b.cam_to_world));
  EXPECT_EQ(a.local_points, b.local_points);
  EXPECT_EQ(a.world_points, b.world_points);
  EXPECT_EQ(a.confidence, b.confidence);
  EXPECT_EQ(a.semantics, b.semantics);
  EXPECT_EQ(a.motion, b.motion);
  EXPECT_EQ(a.instance, b.instance);
  EXPECT_EQ(a.image, b.image);
}

TEST(PredictionIo, RoundTripKeepsEveryField) {
  const auto dir = test::scratch_dir("prediction_roundtrip");
  const Prediction p = small_prediction();
  save_prediction(p, dir / "p.npz");
  const Prediction q = load_prediction(dir / "p.npz");
  ASSERT_EQ(q.frames.size(), p.frames.size());
  EXPECT_EQ(q.width, 4);
  EXPECT_EQ(q.height, 3);
  EXPECT_EQ(q.observed, 2);
  EXPECT_EQ(q.future, 1);
  EXPECT_EQ(q.model, "test-model");
  EXPECT_EQ(q.num_windows(), 2);
  for (size_t i = 0; i < p.frames.size(); ++i) {
    const auto& b = q.frames[i];
    expect_same_frame(p.frames[i], b);
    EXPECT_FLOAT_EQ(b.intrinsics.fx, 3);
    EXPECT_FLOAT_EQ(b.intrinsics.cy, 1.5f);
  }
}

// --half: the maps are '<f2' in the file, each value within half a float16 step (relative 2^-11) of
// the original after loading; poses, intrinsics and images are exact; the file is smaller.
TEST(PredictionIo, HalfMapsRoundTripWithinFloat16Precision) {
  const auto dir = test::scratch_dir("prediction_half");
  const Prediction p = small_prediction();
  save_prediction(p, dir / "full.npz");
  save_prediction(p, dir / "half.npz", true);
  const NpzArchive npz = read_npz(dir / "half.npz");
  for (const char* name : {"local_points", "depth", "points", "conf", "motion", "semantics"})
    EXPECT_EQ(npz.at(name).dtype, "<f2") << name;
  EXPECT_EQ(npz.at("camera_poses").dtype, "<f4");
  EXPECT_LT(std::filesystem::file_size(dir / "half.npz"), std::filesystem::file_size(dir / "full.npz"));
  const Prediction q = load_prediction(dir / "half.npz");
  ASSERT_EQ(q.frames.size(), p.frames.size());
  auto near = [](const std::vector<float>& a, const std::vector<float>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i)
      ASSERT_NEAR(b[i], a[i], std::abs(a[i]) / 2048 + 1e-7f) << what << " value " << i;
  };
  for (size_t i = 0; i < p.frames.size(); ++i) {
    const auto &a = p.frames[i], &b = q.frames[i];
    near(a.local_points, b.local_points, "local_points");
    near(a.world_points, b.world_points, "world_points");
    near(a.confidence, b.confidence, "confidence");
    near(a.motion, b.motion, "motion");
    near(a.semantics, b.semantics, "semantics");
    EXPECT_EQ(a.cam_to_world, b.cam_to_world);
    EXPECT_EQ(a.image, b.image);
    EXPECT_EQ(a.frame_index, b.frame_index);
  }
}

TEST(PredictionIo, WorldPointsArePoseTimesLocal) {
  PredictedFrame f;
  f.local_points = {1, 2, 3};
  f.cam_to_world << 0, -1, 0, 10, 1, 0, 0, 20, 0, 0, 1, 30, 0, 0, 0, 1;
  update_world_points(f);
  EXPECT_EQ(f.world_points, (std::vector<float>{8, 21, 33}));
}

TEST(PredictionIo, IntrinsicsFitRecoversPinhole) {
  const int w = 20, h = 10;
  std::vector<float> pts;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = 2.0f + 0.1f * x;
      pts.insert(pts.end(), {(x - 9.5f) / 15.0f * z, (y - 4.5f) / 16.0f * z, z});
    }
  const Intrinsics k = fit_intrinsics(pts, w, h);
  EXPECT_NEAR(k.fx, 15, 1e-3);
  EXPECT_NEAR(k.fy, 16, 1e-3);
  EXPECT_NEAR(k.cx, 9.5, 1e-3);
  EXPECT_NEAR(k.cy, 4.5, 1e-3);
}

TEST(PredictionIo, OtherFormatVersionIsRefusedByName) {
  const auto dir = test::scratch_dir("prediction_version");
  NpzWriter w;
  w.add<int32_t>("format_version", {}, std::vector<int32_t>{99});
  w.add<float>("camera_poses", {1, 4, 4}, std::vector<float>(16, 0));
  w.write(dir / "old.npz");
  try {
    load_prediction(dir / "old.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("old.npz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos);
  }
}

TEST(PredictionIo, MismatchedShapeIsNamed) {
  const auto dir = test::scratch_dir("prediction_shape");
  NpzWriter w;
  w.add<float>("camera_poses", {2, 4, 4}, std::vector<float>(32, 0));
  w.add<float>("local_points", {2, 3, 4, 3}, std::vector<float>(72, 1));
  w.add<float>("conf", {2, 3, 5}, std::vector<float>(30, 1));
  w.write(dir / "bad.npz");
  try {
    load_prediction(dir / "bad.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'conf'"), std::string::npos) << e.what();
  }
}

// numpy.load must open what lfg4d writes: the point of the format.
TEST(PredictionIo, NumpyLoadsOurArchive) {
  if (test::run_command("/usr/bin/python3 -c 'import numpy'") != 0) GTEST_SKIP() << "python3-numpy not installed";
  const auto dir = test::scratch_dir("prediction_numpy");
  save_prediction(small_prediction(), dir / "p.npz");
  std::string out;
  const int rc = test::run_command(
      "/usr/bin/python3 -c \"import numpy as n; d=n.load('" + (dir / "p.npz").string() +
          "'); print(d['points'].shape, d['points'].dtype, d['segmentation'].shape, d['is_future'].tolist(), "
          "float(d['points'][1,2,3,2]))\"",
      &out);
  ASSERT_EQ(rc, 0) << out;
  // frame 1 (window 0, frame_index 1) is translated by z=1; pixel (x=3,y=2) = index 11 has local z 12.
  EXPECT_NE(out.find("(6, 3, 4, 3) float32 (6, 3, 4) [False, False, True, False, False, True] 13.0"), std::string::npos)
      << out;
}

// The viewer reads a scene folder's prediction a frame at a time: each frame it reads is the frame the
// whole-file reader gives, at float32 and float16, and only the frame list is held.
TEST(PredictionFrames, AFrameReadOnItsOwnIsTheFrameTheWholeFileGives) {
  const auto dir = test::scratch_dir("prediction_frames");
  Prediction p = small_prediction();
  for (auto& f : p.frames) f.instance.assign(p.pixels(), f.frame_index + 1);
  for (const bool half : {false, true}) {
    save_prediction(p, dir / "p.npz", half);
    const Prediction whole = load_prediction(dir / "p.npz");
    const PredictionFrames file(dir / "p.npz");
    EXPECT_EQ(file.width(), 4);
    EXPECT_EQ(file.height(), 3);
    ASSERT_EQ(file.frames().size(), whole.frames.size());
    for (size_t k = 0; k < whole.frames.size(); ++k) {
      EXPECT_TRUE(file.frames()[k].local_points.empty()) << "the frame list holds no maps";
      expect_same_frame(whole.frames[k], file.frame(k));
    }
    EXPECT_THROW(file.frame(whole.frames.size()), Error);
  }
}

TEST(PredictionFrames, ACompressedArchiveIsRefusedNamingTheFile) {
  if (test::run_command("/usr/bin/python3 -c 'import numpy'") != 0) GTEST_SKIP() << "python3-numpy not installed";
  const auto npz = test::scratch_dir("prediction_frames_deflated") / "z.npz";
  ASSERT_EQ(test::run_command("/usr/bin/python3 -c \"import numpy as n; n.savez_compressed('" + npz.string() +
                              "', camera_poses=n.zeros((1,4,4),'f4'), local_points=n.ones((1,2,2,3),'f4'))\""),
            0);
  ASSERT_NO_THROW(load_prediction(npz)) << "the whole-file reader takes it";
  try {
    PredictionFrames{npz};
    FAIL() << "a deflated archive was read a frame at a time";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(npz.string()), std::string::npos) << e.what();
  }
}
