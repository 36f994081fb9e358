// Fusion against the ground truth of the real synthetic world (recon/synth), rendered small and short
// (154x84, 12 frames at 10 Hz) so each test takes a few seconds: the ground-truth point maps are cut
// into overlapping windows, each moved by a random similarity as the model's output would be, then
// fused. Checked: the static cloud against the true surfaces, the trajectory, moving objects as tracked
// instances with their true motion, the geometric motion fallback, parked cars, and the poses that
// predicted frames give the instances.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <map>

#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/fuse.h"
#include "recon/fusion/dense_flow.h"
#include "recon/fusion/geometric_motion.h"
#include "recon/fusion/point_index.h"
#include "recon/fusion/rigid_flow.h"
#include "recon/fusion/sim3.h"
#include "recon/gray_image.h"
#include "recon/semantics.h"
#include "recon/synth/street.h"
#include "recon/synth/world.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::fusion {
namespace {

constexpr uint64_t kSeed = 3;

SynthOptions small_options() {
  SynthOptions o;
  o.seed = kSeed;
  o.frames = 12;
  o.hz = 10;
  o.width = 308;
  o.height = 168;
  return o;
}

const SynthClip& clip() {
  static const SynthClip c = render_synthetic_clip(small_options());
  return c;
}

// True world-frame velocity of every object (m/s) by instance id. Objects move at a constant speed
// along a constant heading in the street frame (recon/synth/street.h: X along the road, Y left, Z up);
// the world frame (world.h) has x right, y down, z along the road.
std::map<int, Eigen::Vector3d> true_velocities() {
  const SynthOptions o = small_options();
  const synth::Street street = synth::build_street(o.seed, o.frames / o.hz);
  std::map<int, Eigen::Vector3d> v;
  for (const auto& obj : street.objects) {
    const double s = obj.speed;
    v[obj.info.instance] = Eigen::Vector3d(-s * std::sin(obj.heading), 0, s * std::cos(obj.heading));
  }
  return v;
}

// Ground-truth static surface samples (truth world frame) with their normals from neighbouring pixels.
struct TruthSurface {
  std::vector<Eigen::Vector3f> points, normals;
  std::unique_ptr<PointIndex> index;
};

const TruthSurface& truth_surface() {
  static const TruthSurface surface = [] {
    TruthSurface s;
    const Prediction& gt = clip().gt;
    const int w = gt.width, h = gt.height;
    for (const auto& f : gt.frames) {
      auto at = [&](int x, int y) { return Eigen::Map<const Eigen::Vector3f>(&f.world_points[3 * (static_cast<size_t>(y) * w + x)]); };
      auto depth = [&](int x, int y) { return f.local_points[3 * (static_cast<size_t>(y) * w + x) + 2]; };
      for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
          const size_t i = static_cast<size_t>(y) * w + x;
          if (f.confidence[i] == 0 || f.motion[i] > 0.5f) continue;
          // Tangents towards the neighbour on the same surface (the nearer in depth) in x and in y.
          auto tangent = [&](int dx, int dy) -> Eigen::Vector3f {
            const float d = depth(x, y), a = std::abs(depth(x + dx, y + dy) - d), b = std::abs(depth(x - dx, y - dy) - d);
            if (std::min(a, b) > 0.02f * d) return Eigen::Vector3f::Zero();
            return a < b ? Eigen::Vector3f(at(x + dx, y + dy) - at(x, y)) : Eigen::Vector3f(at(x, y) - at(x - dx, y - dy));
          };
          // Without a normal (a one-pixel-wide surface, a depth edge), the distance is point to point.
          const Eigen::Vector3f n = tangent(1, 0).cross(tangent(0, 1));
          s.points.push_back(at(x, y));
          s.normals.push_back(n.norm() > 1e-9f ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::Zero());
        }
    }
    s.index = std::make_unique<PointIndex>(s.points);
    return s;
  }();
  return surface;
}

struct CloudError {
  double accuracy = 0;             // mean distance of fused points to the true surface (point to tangent plane), m
  double completeness_median = 0;  // median distance of true surface samples to the nearest fused point, m
  double completeness_p90 = 0;     // its 90th percentile (far surfaces, sampled a metre apart, and depth edges)
};

float percentile(std::vector<float> v, double q) {
  auto at = v.begin() + static_cast<long>(q * (v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

CloudError cloud_error(const PointCloud& cloud, const Sim3& world_to_truth) {
  const TruthSurface& truth = truth_surface();
  std::vector<Eigen::Vector3f> fused;
  for (const auto& p : cloud.position) fused.push_back(world_to_truth(p.cast<double>()).cast<float>());
  CloudError e;
  for (const auto& p : fused) {
    uint32_t j;
    float d2;
    truth.index->nearest(p, j, d2);
    const Eigen::Vector3f& n = truth.normals[j];
    e.accuracy += n.squaredNorm() > 0 ? std::abs(n.dot(p - truth.points[j])) : std::sqrt(d2);
  }
  e.accuracy /= fused.size();
  const PointIndex index(fused);
  std::vector<float> completeness;
  for (const auto& q : truth.points) {
    uint32_t j;
    float d2;
    index.nearest(q, j, d2);
    completeness.push_back(std::sqrt(d2));
  }
  e.completeness_median = percentile(completeness, 0.5);
  e.completeness_p90 = percentile(completeness, 0.9);
  return e;
}

// 12 frames in windows of 6 with a stride of 3 (3 shared frames): windows start at 0, 3, 6.
test::WindowCut windows_of_six(int future, float noise, float outliers, uint32_t seed) {
  test::WindowCut cut;
  cut.size = 6;
  cut.stride = 3;
  cut.future = future;
  cut.depth_noise = noise;
  cut.outlier_fraction = outliers;
  cut.seed = seed;
  return cut;
}

TEST(FusionSynth, ExactWindowsFuseToTheTrueStaticSceneAndTrajectory) {
  const Prediction& gt = clip().gt;
  std::vector<Eigen::Matrix4f> truth;
  const Prediction windows = test::cut_into_windows(gt, windows_of_six(0, 0, 0, 31), &truth);
  ASSERT_EQ(windows.num_windows(), 3);
  const Scene4D scene = fuse_prediction(windows, {});
  const Sim3 s0 = test::scene_to_truth(scene, truth);
  const double voxel = scene.voxel_size * s0.scale;  // metres
  const double ate = test::trajectory_ate(test::observed_centres(scene), gt);
  const CloudError e = cloud_error(scene.static_cloud, s0);
  std::printf("[ synth exact ] voxel %.3f m, %zu static points: ATE %.2e m, accuracy %.2e m (%.3f voxel), completeness "
              "median %.3f m (%.2f voxel), 90th percentile %.3f m (pixels are %.2f m apart at 10 m)\n",
              voxel, scene.static_cloud.size(), ate, e.accuracy, e.accuracy / voxel, e.completeness_median,
              e.completeness_median / voxel, e.completeness_p90, 10 / clip().K.fx);
  EXPECT_LT(ate, 1e-3);  // metres, over a ~10 m path
  EXPECT_LT(e.accuracy, 0.1 * voxel);
  EXPECT_LT(e.completeness_median, 0.5 * voxel);
}

TEST(FusionSynth, NoisyWindowsWithOutliersStayAligned) {
  const Prediction& gt = clip().gt;
  std::vector<Eigen::Matrix4f> truth;
  // 1 % Gaussian depth noise on every pixel, 10 % of the pixels with their depth scaled by U(0.3, 3).
  const Prediction windows = test::cut_into_windows(gt, windows_of_six(0, 0.01f, 0.10f, 37), &truth);
  const Scene4D scene = fuse_prediction(windows, {});
  const Sim3 s0 = test::scene_to_truth(scene, truth);
  double worst_scale = 0, worst_rotation = 0;
  for (int w = 1; w < 3; ++w) {
    const Sim3 expected = s0.inverse() * Sim3::from_matrix(truth[w]);
    const Sim3 got = Sim3::from_matrix(scene.windows[w].window_to_world);
    worst_scale = std::max(worst_scale, std::abs(got.scale / expected.scale - 1));
    worst_rotation = std::max(worst_rotation, (got.rotation - expected.rotation).norm());
  }
  const double ate = test::trajectory_ate(test::observed_centres(scene), gt);
  const CloudError e = cloud_error(scene.static_cloud, s0);
  const double voxel = scene.voxel_size * s0.scale;
  std::printf("[ synth noisy ] 1%% depth noise + 10%% outliers: scale error %.2e, rotation error %.2e, ATE %.4f m, "
              "accuracy %.4f m (%.2f voxel), completeness median %.3f m\n",
              worst_scale, worst_rotation, ate, e.accuracy, e.accuracy / voxel, e.completeness_median);
  EXPECT_LT(worst_scale, 5e-3);
  EXPECT_LT(worst_rotation, 5e-3);
  EXPECT_LT(ate, 0.02);
  // 1 % of the 10-50 m depths is 0.1-0.5 m per pixel; a voxel holds only 1-3 pixels at this resolution.
  EXPECT_LT(e.accuracy, 0.3);
}


// Moving objects of the clip seen in at least `min_frames` frames with at least `min_pixels` pixels.
std::vector<int> visible_moving_objects(const Prediction& gt, size_t min_pixels, int min_frames) {
  std::map<int, int> frames_seen;
  for (const auto& f : gt.frames) {
    std::map<int, size_t> pixels;
    for (size_t i = 0; i < gt.pixels(); ++i)
      if (f.motion[i] > 0.5f) ++pixels[f.instance[i]];
    for (const auto& [id, count] : pixels) frames_seen[id] += count >= min_pixels;
  }
  std::vector<int> out;
  for (const auto& [id, frames] : frames_seen)
    if (frames >= min_frames) out.push_back(id);
  return out;
}

// For each fused instance, the ground-truth instances of its dynamic points (observed frames): each
// point votes for the instance of the nearest moving ground-truth pixel of its frame.
std::map<int, std::map<int, size_t>> instance_votes(const Scene4D& scene, const Sim3& to_truth) {
  const Prediction& gt = clip().gt;
  std::map<int, std::map<int, size_t>> votes;  // fused instance -> ground-truth instance -> points
  for (const auto& d : scene.dynamic_frames) {
    if (d.is_future) continue;
    const PredictedFrame& f = gt.frames.at(static_cast<size_t>(d.frame_index));
    std::vector<Eigen::Vector3f> points;
    std::vector<int> ids;
    for (size_t i = 0; i < gt.pixels(); ++i)
      if (f.motion[i] > 0.5f) {
        points.emplace_back(&f.world_points[3 * i]);
        ids.push_back(f.instance[i]);
      }
    if (points.empty()) continue;
    const PointIndex index(points);
    for (size_t k = 0; k < d.points.size(); ++k) {
      uint32_t j;
      float d2;
      index.nearest(to_truth(d.points.position[k].cast<double>()).cast<float>(), j, d2);
      ++votes[d.instance[k]][ids[j]];
    }
  }
  return votes;
}

// RMS error (m) of an instance's displacement since its first pose against the object's true motion.
double trajectory_error(const DynamicInstance& inst, const Sim3& to_truth, const Eigen::Vector3d& velocity) {
  const Eigen::Vector3d o0 = to_truth(inst.object_to_world[0].topRightCorner<3, 1>().cast<double>());
  double sum = 0;
  for (size_t k = 0; k < inst.times.size(); ++k) {
    const Eigen::Vector3d o = to_truth(inst.object_to_world[k].topRightCorner<3, 1>().cast<double>());
    sum += ((o - o0) - velocity * (inst.times[k] - inst.times[0])).squaredNorm();
  }
  return std::sqrt(sum / inst.times.size());
}

TEST(FusionSynth, EachMovingObjectBecomesOneInstanceOnItsTrueTrajectory) {
  const Prediction& gt = clip().gt;
  std::vector<Eigen::Matrix4f> truth;
  const Prediction windows = test::cut_into_windows(gt, windows_of_six(0, 0, 0, 41), &truth);
  FuseReport report;
  FuseOptions options;
  options.motion = MotionSource::Model;  // the ground truth's motion masks
  const Scene4D scene = fuse_prediction(windows, options, &report);
  EXPECT_EQ(report.motion_source, "model");
  const Sim3 to_truth = test::scene_to_truth(scene, truth);
  // Asserted for the moving cars of the clip (100+ pixels in 6+ frames); pedestrians (10-40 pixels, legs
  // and arms swinging: not rigid) and glimpses are printed only.
  const auto objects = visible_moving_objects(gt, 10, 3);
  const auto cars = visible_moving_objects(gt, 100, 6);
  ASSERT_GE(cars.size(), 3u) << "the seed's clip should show three moving cars";
  const auto votes = instance_votes(scene, to_truth);
  const auto velocity = true_velocities();
  for (int object : objects) {
    // The object's points: how many any instance holds, and how many the one holding most of them.
    size_t total = 0, assigned = 0, best = 0;
    int best_instance = -1;
    for (const auto& [inst, by_truth] : votes) {
      const auto it = by_truth.find(object);
      if (it == by_truth.end()) continue;
      total += it->second;
      if (inst < 0) continue;
      assigned += it->second;
      if (it->second > best) {
        best = it->second;
        best_instance = inst;
      }
    }
    const bool car = std::count(cars.begin(), cars.end(), object) > 0;
    if (best_instance < 0) {
      std::printf("[ synth dynamic ] object %d (%s): no instance\n", object, clip().objects[object - 1].kind.c_str());
      EXPECT_FALSE(car) << "object " << object;
      continue;
    }
    size_t instance_total = 0;
    for (const auto& [id, count] : votes.at(best_instance)) instance_total += count;
    const DynamicInstance& inst = scene.instances[best_instance];
    const double error = trajectory_error(inst, to_truth, velocity.at(object));
    const double travelled = velocity.at(object).norm() * (inst.times.back() - inst.times.front());
    std::printf("[ synth dynamic ] object %d (%s%s): %.0f%% of its points tracked, %.0f%% of those in instance %d (%.0f%% "
                "of which are the object's), %zu poses, trajectory RMS error %.3f m over %.2f m travelled\n",
                object, clip().objects[object - 1].kind.c_str(), car ? ", asserted" : "", 100.0 * assigned / total,
                100.0 * best / assigned, best_instance, 100.0 * best / instance_total, inst.times.size(), error, travelled);
    if (!car) continue;
    EXPECT_GT(static_cast<double>(best) / assigned, 0.95) << "object " << object << " is split over instances";
    EXPECT_GT(static_cast<double>(best) / instance_total, 0.95) << "object " << object << "'s instance holds others";
    EXPECT_GT(static_cast<double>(assigned) / total, 0.9) << "object " << object;
    EXPECT_GE(inst.times.size(), 12u);  // seen in every frame, one instance throughout
    EXPECT_LT(error, 0.05 * travelled) << "object " << object;
  }
  // Parked cars stay in the static cloud: their ground-truth pixels have a static point within a voxel.
  const PointIndex statics([&] {
    std::vector<Eigen::Vector3f> p;
    for (const auto& q : scene.static_cloud.position) p.push_back(to_truth(q.cast<double>()).cast<float>());
    return p;
  }());
  const double voxel = scene.voxel_size * to_truth.scale;
  size_t parked = 0, covered = 0;
  for (const auto& f : gt.frames)
    for (size_t i = 0; i < gt.pixels(); ++i) {
      const int id = f.instance[i];
      if (id == 0 || clip().objects[id - 1].moving || clip().objects[id - 1].kind != "car") continue;
      uint32_t j;
      float d2;
      statics.nearest(Eigen::Map<const Eigen::Vector3f>(&f.world_points[3 * i]), j, d2);
      ++parked;
      covered += std::sqrt(d2) < voxel;
    }
  std::printf("[ synth dynamic ] %zu of %zu parked-car pixels have a static point within a voxel\n", covered, parked);
  ASSERT_GT(parked, 500u) << "the seed's clip should show parked cars";
  EXPECT_GT(covered, parked * 9 / 10);
}

// Ground-truth pixel masks per frame: moving objects, and parked cars.
struct PixelTruth {
  std::vector<std::vector<uint8_t>> moving, parked;
};

PixelTruth pixel_truth(const Prediction& gt) {
  PixelTruth t;
  for (const auto& f : gt.frames) {
    t.moving.emplace_back(gt.pixels());
    t.parked.emplace_back(gt.pixels());
    for (size_t i = 0; i < gt.pixels(); ++i) {
      const int id = f.instance[i];
      t.moving.back()[i] = f.motion[i] > 0.5f;
      t.parked.back()[i] = id > 0 && !clip().objects[id - 1].moving && clip().objects[id - 1].kind == "car";
    }
  }
  return t;
}

// Issue 30's synthetic case, with OpenCV's flow of the rendered frames. Before the flow was guided by
// the static world's (dense_flow.h guided_flow): IoU 0.053, and 36511 of 72124 parked-car pixels
// flagged, because DIS lost the two near parked cars the camera passes (8-32 px off). Guided: IoU 0.270,
// precision 0.988, 11 parked-car pixels. The goal's IoU 0.5 is not met: of the three moving cars, 88
// crosses the view and is found; 70 drives ahead to one side at 0.84 m/s across the line of sight, under
// the 1 m/s floor (0.5 m/s would find it, IoU 0.484, but flags more parked cars on kitti-seq1), and 74
// straight ahead along it, 0.1-0.2 px a frame: what the rule cannot see (geometric_motion.h).
TEST(FusionSynth, GeometricMotionLeavesParkedCarsStaticAndFindsTheCarThatCrossesTheView) {
  // The synthetic clip's exact geometry and semantics with OpenCV's flow of its rendered frames: the
  // method as fusion runs it, on a prediction without a motion head.
  Prediction gt = clip().gt;
  const PixelTruth truth = pixel_truth(gt);
  for (auto& f : gt.frames) f.motion.clear();
  const FilterOptions filter;
  std::vector<double> times;
  for (const auto& f : gt.frames) times.push_back(f.time);
  FilteredFrames filtered(gt, filter);
  auto frame = [&](int k) { return align_frame(gt.frames[k], gt.width, gt.height, Sim3{}, filtered.keep(gt.frames[k])); };
  auto flow = [&](int k, const cv::Mat& guide) {
    return guided_flow(gray_image(gt.frames[k], gt.width, gt.height), gray_image(gt.frames[k + 1], gt.width, gt.height),
                       guide);
  };
  const auto result = geometric_motion(static_cast<int>(gt.frames.size()), frame, flow, times, {});
  for (const auto& t : result.tracks)
    std::printf("[ synth geometric motion ] track %d: %s, frames %d-%d, %d steps (%d from the road), residual %.2f px, "
                "%.2f m/s: %s\n",
                t.id, kClassNames[t.label], t.first_frame, t.last_frame, t.steps, t.contact_steps, t.residual_px,
                t.speed_mps, t.moving ? "moving" : "still");
  const auto cars = visible_moving_objects(clip().gt, 100, 6);
  size_t inter = 0, uni = 0, parked = 0, parked_flagged = 0, true_pixels = 0, flagged_pixels = 0;
  std::map<int, std::pair<size_t, size_t>> car_found;  // moving car -> (flagged, pixels)
  for (size_t k = 0; k < gt.frames.size(); ++k) {
    const AlignedFrame a = frame(static_cast<int>(k));
    std::vector<uint8_t> flagged(gt.pixels(), 0);
    for (const auto& r : result.moving[k])
      for (uint32_t i : r.pixels) flagged[i] = 1;
    for (size_t i = 0; i < gt.pixels(); ++i) {
      if (!a.keep[i]) continue;
      true_pixels += truth.moving[k][i];
      flagged_pixels += flagged[i];
      inter += truth.moving[k][i] && flagged[i];
      uni += truth.moving[k][i] || flagged[i];
      parked += truth.parked[k][i];
      parked_flagged += truth.parked[k][i] && flagged[i];
      const int id = gt.frames[k].instance[i];
      if (std::count(cars.begin(), cars.end(), id)) {
        car_found[id].first += flagged[i];
        ++car_found[id].second;
      }
    }
  }
  const double iou = static_cast<double>(inter) / std::max<size_t>(uni, 1);
  const double precision = static_cast<double>(inter) / std::max<size_t>(flagged_pixels, 1);
  std::printf("[ synth geometric motion ] IoU %.3f with all true moving pixels (%zu true, %zu flagged, precision %.3f); "
              "%zu of %zu parked-car pixels flagged; recall of the moving cars:",
              iou, true_pixels, flagged_pixels, precision, parked_flagged, parked);
  for (const auto& [id, found] : car_found) std::printf(" %d: %.3f", id, static_cast<double>(found.first) / found.second);
  std::printf("\n");
  EXPECT_GT(iou, 0.25);
  EXPECT_GT(precision, 0.95);
  ASSERT_EQ(car_found.size(), cars.size());
  constexpr int kCrossing = 88;
  ASSERT_TRUE(car_found.count(kCrossing));
  EXPECT_GT(static_cast<double>(car_found[kCrossing].first) / car_found[kCrossing].second, 0.5);
  ASSERT_GT(parked, 500u) << "the seed's clip should show parked cars";
  EXPECT_LT(parked_flagged, parked / 100);
}

TEST(FusionSynth, PredictedFramesGiveInstancesPredictedPoses) {
  const Prediction& gt = clip().gt;
  std::vector<Eigen::Matrix4f> truth;
  // Windows 0 and 1 each predict 2 frames past their last observed one (frames 6, 7 and 9, 10),
  // here the ground truth itself: a perfect prediction must agree with what is observed there later.
  const Prediction windows = test::cut_into_windows(gt, windows_of_six(2, 0, 0, 43), &truth);
  const Scene4D scene = fuse_prediction(windows, {});
  size_t predicted = 0;
  double worst = 0;
  for (const auto& inst : scene.instances)
    for (const auto& p : inst.predicted) {
      ++predicted;
      EXPECT_TRUE(p.predicted_from == 5 || p.predicted_from == 8) << p.predicted_from;
      EXPECT_GT(p.frame_index, p.predicted_from);
      EXPECT_NEAR(p.time, p.frame_index / 10.0, 1e-9);
      const auto key = std::find(inst.frame_index.begin(), inst.frame_index.end(), p.frame_index);
      if (key == inst.frame_index.end()) continue;  // not observed in that frame
      const Eigen::Matrix4f& observed = inst.object_to_world[key - inst.frame_index.begin()];
      worst = std::max(worst, static_cast<double>((p.object_to_world.topRightCorner<3, 1>() - observed.topRightCorner<3, 1>()).norm()));
    }
  const double metres = worst * Sim3::from_matrix(truth[0]).scale;
  std::printf("[ synth predicted poses ] %zu predicted instance poses, worst distance to the observed pose %.4f m\n", predicted, metres);
  EXPECT_GE(predicted, 4u);
  EXPECT_LT(metres, 0.05);
  for (const auto& inst : scene.instances)
    for (bool future : inst.is_future) EXPECT_FALSE(future);  // track keys stay observed (splats interpolate them)
}

// Issue 28 item 3: one fusion filters each frame once and shares the mask with chaining, the road
// planes, the voxel size and the voxel fusion; the scene is the one a fresh filter per request gives.
TEST(FusionSynth, EachFrameIsFilteredOnceHoweverManyStepsAskForIt) {
  const Prediction windows = test::cut_into_windows(clip().gt, windows_of_six(2, 0, 0, 43));
  FuseReport report;
  const Scene4D scene = fuse_prediction(windows, {}, &report);
  EXPECT_EQ(report.filtered_frames, static_cast<int>(windows.frames.size())) << "every frame is used, each filtered once";
  EXPECT_GT(report.filter_requests, report.filtered_frames + 3) << "the overlaps and road planes asked again";
  // The chain alone, with masks of its own, places the windows exactly as the shared masks did.
  const ChainResult alone = chain_windows(windows, FilterOptions{}, ChainOptions{});
  ASSERT_EQ(alone.alignments.size(), scene.windows.size());
  for (size_t w = 0; w < scene.windows.size(); ++w) EXPECT_EQ(alone.alignments[w].window_to_world, scene.windows[w].window_to_world);
}

}  // namespace
}  // namespace lfg::fusion
