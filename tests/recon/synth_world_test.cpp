// Ground truth of the synthetic world is exact and self-consistent, and the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"

using namespace lfg;

namespace {

SynthOptions small_options(uint64_t seed = 7) {
  SynthOptions o;
  o.seed = seed;
  o.frames = 8;
  o.hz = 10;
  o.width = 154;
  o.height = 84;
  return o;
}

const SynthClip& small_clip() {
  static const SynthClip clip = render_synthetic_clip(small_options());
  return clip;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Vector3f point(const std::vector<float>& v, size_t px) { return {v[px * 3], v[px * 3 + 1], v[px * 3 + 2]}; }

}  // namespace

TEST(SynthWorld, ClipHasEveryGroundTruthMapFilled) {
  const SynthClip& clip = small_clip();
  const Prediction& gt = clip.gt;
  EXPECT_EQ(gt.kind, Prediction::Kind::GroundTruth);
  ASSERT_EQ(gt.frames.size(), 8u);
  ASSERT_EQ(clip.frames.size(), 8u);
  EXPECT_EQ(gt.width, 154);
  EXPECT_EQ(gt.height, 84);
  const size_t n = gt.pixels();
  for (size_t i = 0; i < gt.frames.size(); ++i) {
    const PredictedFrame& f = gt.frames[i];
    EXPECT_EQ(f.frame_index, static_cast<int>(i));
    EXPECT_EQ(f.window, 0);
    EXPECT_FALSE(f.is_future);
    EXPECT_DOUBLE_EQ(f.time, i / 10.0);
    EXPECT_EQ(f.local_points.size(), n * 3);
    EXPECT_EQ(f.world_points.size(), n * 3);
    EXPECT_EQ(f.confidence.size(), n);
    EXPECT_EQ(f.semantics.size(), n * kNumClasses);
    EXPECT_EQ(f.motion.size(), n);
    EXPECT_EQ(f.instance.size(), n);
    EXPECT_EQ(f.image.size(), n * 3);
    EXPECT_EQ(0, std::memcmp(f.image.data(), clip.frames[i].data, n * 3));
    EXPECT_TRUE(f.intrinsics.valid());
  }
}

TEST(SynthWorld, WorldPointsArePoseTimesLocalPoints) {
  for (const PredictedFrame& f : small_clip().gt.frames) {
    const Eigen::Matrix3f r = f.cam_to_world.topLeftCorner<3, 3>();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3f::Identity()).norm(), 0, 1e-5);
    for (size_t px = 0; px < f.confidence.size(); px += 7) {
      const Eigen::Vector3f expected = r * point(f.local_points, px) + f.cam_to_world.topRightCorner<3, 1>();
      ASSERT_LT((point(f.world_points, px) - expected).norm(), 1e-4f * (1 + expected.norm())) << "pixel " << px;
    }
  }
}

TEST(SynthWorld, DepthReprojectsToItsPixelThroughTheIntrinsics) {
  const SynthClip& clip = small_clip();
  const Intrinsics& k = clip.K;
  EXPECT_FLOAT_EQ(k.cx, (154 - 1) / 2.0f);
  EXPECT_FLOAT_EQ(k.cy, (84 - 1) / 2.0f);
  for (const PredictedFrame& f : clip.gt.frames)
    for (int y = 0; y < clip.gt.height; ++y)
      for (int x = 0; x < clip.gt.width; ++x) {
        const size_t px = static_cast<size_t>(y) * clip.gt.width + x;
        const Eigen::Vector3f p = point(f.local_points, px);
        ASSERT_GT(p.z(), 0.0f);
        ASSERT_NEAR(k.fx * p.x() / p.z() + k.cx, x, 1e-3);
        ASSERT_NEAR(k.fy * p.y() / p.z() + k.cy, y, 1e-3);
      }
}

TEST(SynthWorld, SkyHasFarDepthAndZeroConfidenceEverythingElseConfidenceOne) {
  size_t sky = 0;
  for (const PredictedFrame& f : small_clip().gt.frames)
    for (size_t px = 0; px < f.confidence.size(); ++px) {
      const bool is_sky = f.label(px) == static_cast<uint8_t>(SemanticClass::Sky);
      sky += is_sky;
      ASSERT_EQ(f.confidence[px], is_sky ? 0.0f : 1.0f);
      if (is_sky) {
        ASSERT_FLOAT_EQ(f.depth(px), kSkyDepth);
        ASSERT_EQ(f.instance[px], 0);
        ASSERT_EQ(f.motion[px], 0.0f);
      } else {
        ASSERT_LT(f.depth(px), kSkyDepth);
      }
      float sum = 0;
      for (int c = 0; c < kNumClasses; ++c) sum += f.semantics[px * kNumClasses + c];
      ASSERT_EQ(sum, 1.0f);  // one-hot
    }
  EXPECT_GT(sky, 0u);
}

TEST(SynthWorld, StaticPointSeenFromAnotherFrameHasOneWorldPosition) {
  const SynthOptions options = small_options();
  const SynthWorld world(options);
  const SynthClip& clip = small_clip();
  const PredictedFrame& first = clip.gt.frames[0];
  const int later = 7;
  const double t = world.frame_time(later);
  const Eigen::Vector3f centre = world.camera_pose(t).topRightCorner<3, 1>();
  int matched = 0, moved = 0, moving_checked = 0;
  for (size_t px = 0; px < first.confidence.size(); px += 3) {
    if (first.confidence[px] == 0) continue;
    const Eigen::Vector3f p = point(first.world_points, px);
    const float distance = (p - centre).norm();
    if (distance > 150) continue;
    const SynthHit hit = world.trace(centre, p - centre, t);
    const bool moving = first.motion[px] > 0.5f;
    if (moving) {
      // A moving object is somewhere else 0.7 s later: the ray no longer ends at the old point.
      ++moving_checked;
      moved += hit.sky || (hit.point - p).norm() > 0.05f;
      continue;
    }
    ASSERT_FALSE(hit.sky) << "pixel " << px;
    // Nothing static can vanish: the ray stops at the point or at something in front of it.
    ASSERT_LT(hit.distance, distance + 1e-3f * distance + 1e-3f) << "pixel " << px;
    if (hit.distance > distance - 0.02f) {
      ASSERT_LT((hit.point - p).norm(), 2e-3f * distance + 1e-3f) << "pixel " << px;
      ++matched;
    }
  }
  EXPECT_GT(matched, 500);
  ASSERT_GT(moving_checked, 0) << "no moving object visible in frame 0";
  EXPECT_GT(moved, moving_checked / 2);
}

TEST(SynthWorld, MotionMaskIsExactlyThePixelsOfMovingObjects) {
  const SynthClip& clip = small_clip();
  std::set<int32_t> moving_seen, static_objects_seen;
  for (size_t i = 0; i < clip.objects.size(); ++i) ASSERT_EQ(clip.objects[i].instance, static_cast<int32_t>(i + 1));
  for (const PredictedFrame& f : clip.gt.frames)
    for (size_t px = 0; px < f.motion.size(); ++px) {
      const int32_t id = f.instance[px];
      ASSERT_GE(id, 0);
      ASSERT_LE(id, static_cast<int32_t>(clip.objects.size()));
      const bool moving = id > 0 && clip.objects[id - 1].moving;
      ASSERT_EQ(f.motion[px], moving ? 1.0f : 0.0f) << "pixel " << px << " instance " << id;
      if (id > 0) (moving ? moving_seen : static_objects_seen).insert(id);
      if (id > 0) ASSERT_TRUE(clip.objects[id - 1].kind != "car" || f.label(px) == static_cast<uint8_t>(SemanticClass::Vehicle));
    }
  EXPECT_FALSE(moving_seen.empty());
  bool parked_car_seen = false;
  for (int32_t id : static_objects_seen) parked_car_seen |= clip.objects[id - 1].kind == "car";
  EXPECT_TRUE(parked_car_seen) << "parked cars are static and must be visible with motion 0";
}

TEST(SynthWorld, DefaultClipCoversAllSevenClasses) {
  SynthOptions o;
  o.seed = 0;
  o.frames = 6;
  o.width = 266;
  o.height = 154;
  const SynthClip clip = render_synthetic_clip(o);
  std::set<int> classes;
  for (const PredictedFrame& f : clip.gt.frames)
    for (size_t px = 0; px < f.confidence.size(); ++px) classes.insert(f.label(px));
  for (int c = 0; c < kNumClasses; ++c) EXPECT_TRUE(classes.count(c)) << "class " << kClassNames[c] << " never appears";
}

TEST(SynthWorld, SameSeedGivesIdenticalBytesForAnyThreadCount) {
  const auto dir = test::scratch_dir("synth_determinism");
  SynthOptions a = small_options(11);
  a.frames = 3;
  SynthOptions b = a;
  b.threads = 1;
  save_prediction(render_synthetic_clip(a).gt, dir / "a.npz");
  save_prediction(render_synthetic_clip(b).gt, dir / "b.npz");
  SynthOptions c = a;
  c.seed = 12;
  save_prediction(render_synthetic_clip(c).gt, dir / "c.npz");
  const std::string bytes_a = file_bytes(dir / "a.npz");
  EXPECT_GT(bytes_a.size(), 100000u);
  EXPECT_TRUE(bytes_a == file_bytes(dir / "b.npz"));
  EXPECT_FALSE(bytes_a == file_bytes(dir / "c.npz"));
}

TEST(SynthWorld, ShorterClipIsThePrefixOfALongerOne) {
  SynthOptions shorter = small_options(5);
  shorter.frames = 2;
  SynthOptions longer = shorter;
  longer.frames = 40;
  const SynthWorld a(shorter), b(longer);
  const PredictedFrame fa = a.render_frame(1), fb = b.render_frame(1);
  EXPECT_TRUE(fa.image == fb.image);
  EXPECT_TRUE(fa.instance == fb.instance);
}

TEST(SynthWorld, EgoDrivesForwardWithSpeedChangesAndALaneChange) {
  SynthOptions o = small_options(3);
  o.frames = 60;
  const SynthWorld world(o);
  std::vector<Eigen::Vector3f> c;
  for (int i = 0; i < 60; ++i) c.push_back(world.camera_pose(world.frame_time(i)).topRightCorner<3, 1>());
  EXPECT_NEAR(c[0].norm(), world.camera_pose(0)(1, 3) * -1, 1e-4);  // starts above the world origin
  double min_step = 1e9, max_step = 0;
  for (int i = 1; i < 60; ++i) {
    const double step = (c[i] - c[i - 1]).norm();
    min_step = std::min(min_step, step), max_step = std::max(max_step, step);
    EXPECT_GT(c[i].z(), c[i - 1].z());  // forward along the road (+z)
    EXPECT_NEAR(c[i].y(), c[0].y(), 1e-4);  // camera height is constant (y down)
  }
  EXPECT_GT(max_step / min_step, 1.2);                     // speed changes
  EXPECT_NEAR(std::abs(c[59].x() - c[0].x()), 3.5, 0.05);  // one lane width sideways
}

TEST(SynthWorld, AVariedCameraKeepsTheGroundTruthExactAndChangesWithTheSeed) {
  std::set<float> focals, heights;
  for (uint64_t seed : {7u, 8u, 9u}) {
    SynthOptions o = small_options(seed);
    o.frames = 2;
    o.vary_camera = true;
    const SynthClip clip = render_synthetic_clip(o);
    const Intrinsics& k = clip.K;
    // 60-95 degrees horizontally.
    const double fov = 2 * std::atan(0.5 * o.width / k.fx) * 180 / M_PI;
    EXPECT_GE(fov, 60 - 1e-3);
    EXPECT_LE(fov, 95 + 1e-3);
    focals.insert(k.fx);
    const SynthWorld world(o);
    heights.insert(world.camera_pose(0)(1, 3));
    // Exact as ever: every pixel's point projects back onto it through the varied intrinsics, and
    // world points are the pose times the local points.
    for (const PredictedFrame& f : clip.gt.frames)
      for (int y = 0; y < o.height; y += 5)
        for (int x = 0; x < o.width; x += 5) {
          const size_t px = static_cast<size_t>(y) * o.width + x;
          const Eigen::Vector3f p = point(f.local_points, px);
          ASSERT_NEAR(k.fx * p.x() / p.z() + k.cx, x, 1e-3);
          ASSERT_NEAR(k.fy * p.y() / p.z() + k.cy, y, 1e-3);
          const Eigen::Vector3f w = f.cam_to_world.topLeftCorner<3, 3>() * p + f.cam_to_world.topRightCorner<3, 1>();
          ASSERT_LT((w - point(f.world_points, px)).norm(), 1e-3f * (1 + p.norm()));
        }
  }
  EXPECT_EQ(focals.size(), 3u);
  EXPECT_EQ(heights.size(), 3u);
  for (float h : heights) EXPECT_TRUE(h <= -1.2f + 1e-4f && h >= -2.0f - 1e-4f) << h;  // y points down
  // The default camera is the one every clip so far had.
  EXPECT_NEAR(2 * std::atan(0.5 * 154 / small_clip().K.fx) * 180 / M_PI, 75.0, 1e-3);
}

TEST(SynthWorld, AVariedLightChangesTheImagesAndNothingElse) {
  int overcast_or_low = 0;
  for (uint64_t seed : {7u, 8u, 9u, 10u}) {
    SynthOptions o = small_options(seed);
    o.frames = 1;
    const SynthClip plain = render_synthetic_clip(o);
    o.vary_light = true;
    const SynthClip lit = render_synthetic_clip(o);
    const PredictedFrame &a = plain.gt.frames[0], &b = lit.gt.frames[0];
    EXPECT_EQ(a.local_points, b.local_points);
    EXPECT_EQ(a.semantics, b.semantics);
    EXPECT_EQ(a.motion, b.motion);
    EXPECT_EQ(a.instance, b.instance);
    EXPECT_NE(a.image, b.image);
    const double mean_a = cv::mean(plain.frames[0])[0], mean_b = cv::mean(lit.frames[0])[0];
    overcast_or_low += mean_b < mean_a - 3 || mean_b > mean_a + 3;
  }
  EXPECT_GT(overcast_or_low, 0) << "no seed's light looked different";
}
