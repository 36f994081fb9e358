// Geometric pose refinement (recon/pose/) against the synthetic world's exact ground truth: a street
// clip rendered small (308x168, 10 Hz, about 1 m between frames). Tracks come from the rendered images,
// depth from the true maps (perturbed where a test says so), and the solved camera motion is compared
// with the true one.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/pose/feature_tracks.h"
#include "recon/pose/pose_refine.h"
#include "recon/pose/window_pose_solver.h"
#include "recon/synth/world.h"
#include "tests/recon/fusion_fixture.h"

namespace lfg::pose {
namespace {

const SynthClip& clip() {
  static const SynthClip c = [] {
    SynthOptions o;
    o.seed = 3;
    o.frames = 12;
    o.hz = 10;
    o.width = 308;
    o.height = 168;
    return render_synthetic_clip(o);
  }();
  return c;
}

cv::Mat gray(int frame) {
  cv::Mat g;
  cv::cvtColor(clip().frames[frame], g, cv::COLOR_RGB2GRAY);
  return g;
}

Eigen::Isometry3d rigid(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = m.cast<double>();
  return t;
}

// Camera `frame` relative to camera `ref`, from the ground truth.
Eigen::Isometry3d true_relative(int ref, int frame) {
  return rigid(clip().gt.frames[ref].cam_to_world).inverse() * rigid(clip().gt.frames[frame].cam_to_world);
}

// A rigid error: `degrees` about a fixed oblique axis and `metres` along another.
Eigen::Isometry3d perturbation(double degrees, double metres) {
  Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  d.linear() = Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d(0.3, 1, -0.2).normalized()).toRotationMatrix();
  d.translation() = metres * Eigen::Vector3d(0.6, -0.3, 0.74).normalized();
  return d;
}

double rotation_degrees(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180 / M_PI;
}

DepthMap true_depth(int frame) {
  const PredictedFrame& f = clip().gt.frames[frame];
  return {f.local_points.data() + 2, clip().gt.width, clip().gt.height, 3};
}

struct Solved {
  WindowPoses poses;
  std::vector<Eigen::Isometry3d> truth;
};

Solved solve(const std::vector<int>& frames, const std::vector<Track>& tracks, const std::vector<DepthMap>& depth,
             const SolverOptions& options = {}) {
  Solved s;
  std::vector<Eigen::Isometry3d> initial;
  for (size_t k = 0; k < frames.size(); ++k) {
    s.truth.push_back(true_relative(frames[0], frames[k]));
    initial.push_back(s.truth.back() * perturbation(3.0 * k, 0.5 * k));
  }
  s.poses = solve_window_poses(tracks, depth, clip().K, initial, options);
  return s;
}

TEST(PoseSolver, RecoversPerturbedPosesFromExactDepth) {
  const std::vector<int> frames{0, 1, 2};
  const auto tracks = track_features({gray(0), gray(1), gray(2)});
  ASSERT_GT(tracks.size(), 200u);
  const Solved s = solve(frames, tracks, {true_depth(0), true_depth(1), true_depth(2)});
  for (size_t k = 1; k < frames.size(); ++k) {
    const double moved = s.truth[k].translation().norm();
    const double t_err = (s.poses.cam_to_ref[k].translation() - s.truth[k].translation()).norm();
    const double r_err = rotation_degrees(s.poses.cam_to_ref[k], s.truth[k]);
    std::printf("[ exact depth ] frame %zu: moved %.3f m, translation error %.4f m, rotation error %.4f deg, scale %.4f\n", k,
                moved, t_err, r_err, s.poses.depth_scale[k]);
    EXPECT_GT(moved, 0.5);
    // Lucas-Kanade measures 1.2-1.7 % less flow than the exact geometry predicts on this expanding
    // view (checked by projecting the true depth with the true poses), so the solved forward motion is
    // short by about 3 %; that is the tracker's accuracy, not the solver's.
    EXPECT_LT(t_err, 0.04 * moved + 0.005);
    EXPECT_LT(r_err, 0.1);
    EXPECT_NEAR(s.poses.depth_scale[k], 1.0, 0.01);
  }
  std::printf("[ exact depth ] reprojection %.3f -> %.3f px, %d of %d observations inliers\n", s.poses.error_before,
              s.poses.error_after, s.poses.inliers, s.poses.observations);
  EXPECT_GT(s.poses.error_before, 5.0);  // the perturbation is visible
  EXPECT_LT(s.poses.error_after, 0.3);
}

TEST(PoseSolver, HoldsWithDepthNoiseAndThirtyPercentOutlierTracks) {
  const std::vector<int> frames{3, 4, 5};
  auto tracks = track_features({gray(3), gray(4), gray(5)});
  ASSERT_GT(tracks.size(), 200u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  int outliers = 0;
  for (auto& t : tracks)  // 30 % of the tracks land 3-15 px off in the later frames
    if (unit(rng) < 0.3) {
      ++outliers;
      for (size_t f = 1; f < t.pixel.size(); ++f) {
        const double a = 2 * M_PI * unit(rng), r = 3 + 12 * unit(rng);
        t.pixel[f] += r * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
    }
  // 5 % multiplicative Gaussian noise on every depth.
  std::normal_distribution<float> noise(0, 0.05f);
  std::vector<std::vector<float>> noisy(frames.size());
  std::vector<DepthMap> depth;
  for (size_t k = 0; k < frames.size(); ++k) {
    const PredictedFrame& f = clip().gt.frames[frames[k]];
    for (size_t i = 0; i < clip().gt.pixels(); ++i) noisy[k].push_back(f.local_points[3 * i + 2] * (1 + noise(rng)));
    depth.push_back({noisy[k].data(), clip().gt.width, clip().gt.height, 1});
  }
  const Solved s = solve(frames, tracks, depth);
  for (size_t k = 1; k < frames.size(); ++k) {
    const double moved = s.truth[k].translation().norm();
    const double t_err = (s.poses.cam_to_ref[k].translation() - s.truth[k].translation()).norm();
    const double r_err = rotation_degrees(s.poses.cam_to_ref[k], s.truth[k]);
    std::printf("[ noise + %d/%zu outlier tracks ] frame %zu: moved %.3f m, translation error %.4f m, rotation error %.4f deg\n",
                outliers, tracks.size(), k, moved, t_err, r_err);
    EXPECT_LT(t_err, 0.08 * moved);  // 3 % from the tracker (see above), the rest from 5 % depth noise
    EXPECT_LT(r_err, 0.2);
  }
}

// A small model's depth on real video is often a ramp across the image (it reads image position): here
// every frame's true depth times exp(0.5 x + 0.8 y) at normalised image position (x, y), the same in each
// frame. Each frame's tilt takes the ramp out (the solved tilt is its negative), so the
// cameras come out nearly as with exact depth; held to the model's depth, the poses absorb the ramp.
TEST(PoseSolver, AModelsDepthRampAcrossTheImageIsTakenOutByEachFramesTilt) {
  const std::vector<int> frames{0, 1, 2};
  const auto tracks = track_features({gray(0), gray(1), gray(2)});
  ASSERT_GT(tracks.size(), 200u);
  const Intrinsics& K = clip().K;
  const Eigen::Vector2d ramp(0.5, 0.8);
  std::vector<std::vector<float>> ramped(frames.size());
  std::vector<DepthMap> depth;
  for (size_t k = 0; k < frames.size(); ++k) {
    const PredictedFrame& f = clip().gt.frames[frames[k]];
    for (size_t i = 0; i < clip().gt.pixels(); ++i) {
      const double x = (static_cast<double>(i % clip().gt.width) - K.cx) / K.fx;
      const double y = (static_cast<double>(i / clip().gt.width) - K.cy) / K.fy;
      ramped[k].push_back(static_cast<float>(f.local_points[3 * i + 2] * std::exp(ramp.x() * x + ramp.y() * y)));
    }
    depth.push_back({ramped[k].data(), clip().gt.width, clip().gt.height, 1});
  }
  SolverOptions held;
  held.depth_tilt_sigma = 0;
  double worst_rotation[2] = {0, 0};  // degrees: with the tilt, held to the model's depth
  for (int pass = 0; pass < 2; ++pass) {
    const Solved s = solve(frames, tracks, depth, pass == 0 ? SolverOptions{} : held);
    for (size_t k = 1; k < frames.size(); ++k) {
      const double moved = s.truth[k].translation().norm();
      const double t_err = (s.poses.cam_to_ref[k].translation() - s.truth[k].translation()).norm();
      const double r_err = rotation_degrees(s.poses.cam_to_ref[k], s.truth[k]);
      std::printf("[ depth ramp, %s ] frame %zu: moved %.3f m, translation error %.4f m, rotation error %.4f deg, tilt (%.3f, %.3f)\n",
                  pass == 0 ? "tilt" : "held", k, moved, t_err, r_err, s.poses.depth_tilt[k].x(), s.poses.depth_tilt[k].y());
      worst_rotation[pass] = std::max(worst_rotation[pass], r_err);
      if (pass == 0) {
        EXPECT_LT(t_err, 0.04 * moved);  // the tracker's 3 % (see above)
        EXPECT_LT(r_err, 0.1);
        EXPECT_LT((s.poses.depth_tilt[k] + ramp).norm(), 0.15);  // the tilt is the ramp, taken out
      } else {
        EXPECT_GT(t_err, 0.04 * moved);
      }
    }
  }
  EXPECT_GT(worst_rotation[1], 2 * worst_rotation[0]) << "the ramp should turn the held solve's cameras";
}

// Far from the camera, turning and sliding sideways move the image alike (to first order), so tracks
// on distant points alone hardly tell them apart: here 300 tracks on a wall 40 m ahead (0.3 px noise),
// the camera driving straight at it 1 m a frame, and the solve starts turned 2 degrees a frame with
// the sideways slide that hides the turn. Without the heading prior the solve keeps part of the turn;
// a car cannot slide, so with the prior it comes out straighter. (The real case, a small model's depth
// on the highway clip, is HighwayDrive's.)
TEST(PoseSolver, TurningIsNotMistakenForSlidingSidewaysWhenTheCameraIsACar) {
  const Intrinsics& K = clip().K;
  const int width = clip().gt.width, height = clip().gt.height;
  const double wall = 40;
  std::vector<float> wall_depth(clip().gt.pixels());
  std::vector<DepthMap> depth;
  std::vector<Eigen::Isometry3d> truth, initial;
  for (int k = 0; k < 3; ++k) {
    std::vector<float>& d = wall_depth;
    std::fill(d.begin(), d.end(), static_cast<float>(wall - k));
    depth.push_back({d.data(), width, height, 1});
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation().z() = k;
    truth.push_back(t);
    Eigen::Isometry3d turned = t;
    turned.linear() = Eigen::AngleAxisd(2.0 * k * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    turned.translation().x() = wall * std::tan(2.0 * k * M_PI / 180);  // the slide that hides the turn
    initial.push_back(turned);
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(10, width - 10), v(10, height - 10);
  std::normal_distribution<double> noise(0, 0.3);
  std::vector<Track> tracks(300);
  for (Track& t : tracks) {
    const Eigen::Vector2d p0(u(rng), v(rng));
    const Eigen::Vector3d x = wall * Eigen::Vector3d((p0.x() - K.cx) / K.fx, (p0.y() - K.cy) / K.fy, 1);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d c = truth[k].inverse() * x;
      const Eigen::Vector2d p(K.fx * c.x() / c.z() + K.cx, K.fy * c.y() / c.z() + K.cy);
      t.pixel.push_back(k == 0 ? p0 : p + Eigen::Vector2d(noise(rng), noise(rng)));
      t.seen.push_back(true);
    }
  }
  SolverOptions sliding;
  sliding.heading_sigma_deg = 0;
  double worst_rotation[2] = {0, 0};  // degrees: with the heading prior, without
  for (int pass = 0; pass < 2; ++pass) {
    const WindowPoses s = solve_window_poses(tracks, depth, K, initial, pass == 0 ? SolverOptions{} : sliding);
    for (int k = 1; k < 3; ++k) {
      const double r_err = rotation_degrees(s.cam_to_ref[k], truth[k]);
      const double t_err = (s.cam_to_ref[k].translation() - truth[k].translation()).norm();
      std::printf("[ wall at %.0f m, %s ] frame %d: translation error %.3f m, rotation error %.3f deg\n", wall,
                  pass == 0 ? "heading prior" : "no prior", k, t_err, r_err);
      worst_rotation[pass] = std::max(worst_rotation[pass], r_err);
    }
  }
  // Measured: 0.16 degrees with the prior (the default 2 degrees), 0.39 without.
  EXPECT_LT(worst_rotation[0], 0.25);
  EXPECT_GT(worst_rotation[1], 2 * worst_rotation[0]) << "without the prior the solve should keep some of the turn";
}

TEST(PoseSolver, AStaticSceneGivesZeroMotion) {
  const auto tracks = track_features({gray(6), gray(6), gray(6)});
  ASSERT_GT(tracks.size(), 200u);
  std::vector<Eigen::Isometry3d> initial{Eigen::Isometry3d::Identity(), perturbation(2, 0.4), perturbation(4, 0.8)};
  const WindowPoses p = solve_window_poses(tracks, {true_depth(6), true_depth(6), true_depth(6)}, clip().K, initial);
  for (int k = 1; k < 3; ++k) {
    EXPECT_LT(p.cam_to_ref[k].translation().norm(), 2e-3) << "frame " << k;
    EXPECT_LT(rotation_degrees(p.cam_to_ref[k], Eigen::Isometry3d::Identity()), 0.01) << "frame " << k;
  }
}

// The clip cut into windows of 3 observed frames sharing one frame, each window in its own similarity
// frame (as a model's output is), with the later cameras of every window knocked off by `degrees` and
// `metres` (window units).
Prediction perturbed_windows(double degrees, double metres) {
  Prediction p = test::cut_into_windows(clip().gt, {3, 2, 0, 0, 0, 17});
  int previous_window = -1, k = 0;
  for (PredictedFrame& f : p.frames) {
    k = f.window == previous_window ? k + 1 : 0;
    previous_window = f.window;
    f.cam_to_world = (rigid(f.cam_to_world) * perturbation(degrees * k, metres * k)).matrix().cast<float>();
    update_world_points(f);
  }
  return p;
}

TEST(PoseRefine, RefinedWindowsChainIntoTheTrueTrajectory) {
  Prediction p = perturbed_windows(3.0, 0.5);
  const double ate_before = test::trajectory_ate(test::observed_centres(fusion::fuse_prediction(p, {})), clip().gt);
  RefineOptions o;
  o.mode = RefineMode::On;
  const RefineReport report = refine_poses(p, o);
  EXPECT_EQ(report.applied, p.num_windows());
  const Scene4D scene = fusion::fuse_prediction(p, {});
  const double ate = test::trajectory_ate(test::observed_centres(scene), clip().gt);
  std::printf("[ chained ] %d windows: whole-clip ATE %.3f m with perturbed poses, %.4f m refined (%.2f s)\n",
              p.num_windows(), ate_before, ate, report.seconds);
  EXPECT_GT(ate_before, 0.1);
  EXPECT_LT(ate, 0.04);  // metres over an ~11 m drive (measured 0.028; 0.177 unrefined)
}

// A camera head whose translations are in units of their own (here 8x its depth's; the bundled model's
// on the highway clip, 12x): refinement re-solves the observed cameras in the depth's units, and the
// head's predicted cameras must follow it there, or each window's prediction leaves the path by 8x the
// true travel (on the highway, the predicted cameras' 2.5x the observed travel, and back again at the
// next window). Against the truth, each window's predicted motion from its last observed camera, then
// the fused scene's predicted cameras against its observed camera of the same frame.
TEST(PoseRefine, PredictedCamerasMoveInTheRefinedUnits) {
  constexpr double kHeadUnits = 8;
  std::vector<Eigen::Matrix4f> window_to_truth;
  Prediction p = test::cut_into_windows(clip().gt, {3, 2, 3, 0, 0, 17}, &window_to_truth);
  std::map<int, Eigen::Isometry3d> first_camera;  // per window, its first observed camera (window units)
  for (const PredictedFrame& f : p.frames)
    if (!f.is_future && !first_camera.count(f.window)) first_camera[f.window] = rigid(f.cam_to_world);
  for (PredictedFrame& f : p.frames) {
    Eigen::Isometry3d from_first = first_camera[f.window].inverse() * rigid(f.cam_to_world);
    from_first.translation() *= kHeadUnits;
    f.cam_to_world = (first_camera[f.window] * from_first).matrix().cast<float>();
    update_world_points(f);
  }
  RefineOptions o;
  o.mode = RefineMode::On;
  const RefineReport report = refine_poses(p, o);
  ASSERT_EQ(report.applied, p.num_windows());

  // Each predicted camera seen from its window's last observed camera, in metres (the window's units
  // times its similarity's scale), against the truth, relative to the true travel.
  double worst = 0;
  int predicted = 0;
  for (int w = 0; w < p.num_windows(); ++w) {
    const PredictedFrame* last = nullptr;
    for (const PredictedFrame& f : p.frames)
      if (f.window == w && !f.is_future && (!last || f.frame_index > last->frame_index)) last = &f;
    ASSERT_NE(last, nullptr);
    const double metres = fusion::Sim3::from_matrix(window_to_truth[w]).scale;
    for (const PredictedFrame& f : p.frames) {
      if (f.window != w || !f.is_future) continue;
      const Eigen::Vector3d got = metres * (rigid(last->cam_to_world).inverse() * rigid(f.cam_to_world)).translation();
      const Eigen::Vector3d truth = true_relative(last->frame_index, f.frame_index).translation();
      worst = std::max(worst, (got - truth).norm() / truth.norm());
      ++predicted;
    }
    EXPECT_NEAR(report.windows[w].future_travel_scale, 1 / kHeadUnits, 0.1 / kHeadUnits) << "window " << w;
  }
  ASSERT_GT(predicted, 6);

  // The fused scene: every predicted camera beside the observed camera of its frame, not 8x as far out.
  const Scene4D scene = fusion::fuse_prediction(p, {});
  std::map<int, Eigen::Vector3f> observed;
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future) observed[c.frame_index] = c.cam_to_world.topRightCorner<3, 1>();
  double worst_fused = 0;
  for (const SceneCamera& c : scene.cameras) {
    if (!c.is_future || !observed.count(c.frame_index)) continue;
    const float travel = (observed[c.frame_index] - observed[c.predicted_from]).norm();
    worst_fused = std::max<double>(worst_fused, (c.cam_to_world.topRightCorner<3, 1>() - observed[c.frame_index]).norm() / travel);
  }
  std::printf("[ predicted cameras ] head in %gx the depth's units: %d predicted cameras, worst %.3f of the true travel off "
              "the truth; in the fused scene, worst %.3f of the observed travel off the observed camera\n",
              kHeadUnits, predicted, worst, worst_fused);
  EXPECT_LT(worst, 0.1);        // 7 (the head's 8x) without the head's units taken out
  EXPECT_LT(worst_fused, 0.1);
}

// A clip has one camera: where the model's focal length is 25 % off in some windows, refinement uses
// the clip's median and those windows refine as well as the rest. With the wrong focal length in every
// window (so the median is wrong too) the drive is measurably worse, so the camera matters here.
TEST(PoseRefine, OneCameraForTheWholeClip) {
  auto rotation_error = [](const std::vector<int>& wrong_windows) {
    Prediction p = perturbed_windows(3.0, 0.5);
    for (PredictedFrame& f : p.frames)
      if (std::find(wrong_windows.begin(), wrong_windows.end(), f.window) != wrong_windows.end()) {
        f.intrinsics.fx *= 1.25f;
        f.intrinsics.fy *= 1.25f;
      }
    RefineOptions o;
    o.mode = RefineMode::On;
    refine_poses(p, o);
    // Mean rotation error of every observed camera relative to the first, against the truth.
    const Scene4D scene = fusion::fuse_prediction(p, {});
    double sum = 0;
    int n = 0;
    for (const SceneCamera& c : scene.cameras) {
      if (c.is_future) continue;
      const Eigen::Isometry3d truth = true_relative(0, c.frame_index), got = rigid(c.cam_to_world);
      sum += rotation_degrees(got, truth);
      ++n;
    }
    return sum / n;
  };
  const int windows = perturbed_windows(0, 0).num_windows();
  ASSERT_GE(windows, 5);
  std::vector<int> all(windows);
  for (int w = 0; w < windows; ++w) all[w] = w;
  const double exact = rotation_error({}), some = rotation_error({1, 3}), every = rotation_error(all);
  std::printf("[ one camera ] mean camera rotation error: exact focal %.3f deg, 25 %% off in windows 1 and 3 %.3f deg, in all %d "
              "windows %.3f deg\n",
              exact, some, windows, every);
  EXPECT_NEAR(some, exact, 1e-6);
  EXPECT_GT(every, exact + 0.05);
}

TEST(PoseRefine, TheWorldFrameIsTheFirstObservedCamera) {
  Prediction p = perturbed_windows(2.0, 0.3);
  const Scene4D scene = fusion::fuse_prediction(p, {});
  ASSERT_FALSE(scene.cameras.empty());
  EXPECT_EQ(scene.cameras[0].frame_index, 0);
  EXPECT_LT((scene.cameras[0].cam_to_world - Eigen::Matrix4f::Identity()).norm(), 1e-5);
}

TEST(PoseRefine, AutoKeepsExactPosesAndGroundTruthIsNeverTouched) {
  Prediction exact = test::cut_into_windows(clip().gt, {3, 2, 0, 0, 0, 17});
  const Prediction original = exact;
  const RefineReport report = refine_poses(exact, RefineOptions{});
  for (size_t i = 0; i < exact.frames.size(); ++i) {
    const Eigen::Isometry3d a = rigid(original.frames[i].cam_to_world), b = rigid(exact.frames[i].cam_to_world);
    const double scale = Eigen::Matrix3d(a.linear()).determinant();
    EXPECT_LT((a.translation() - b.translation()).norm(), 2e-3 * std::cbrt(scale) + 2e-3) << "frame " << i;
  }
  std::printf("[ auto, exact poses ] %d of %d windows refined\n", report.applied, exact.num_windows());

  Prediction gt = clip().gt;
  EXPECT_TRUE(refine_poses_once(gt, RefineOptions{}).is_null());
  EXPECT_EQ(gt.frames[3].cam_to_world, clip().gt.frames[3].cam_to_world);
}

TEST(PoseRefine, APredictionIsRefinedOnceAndRecordsIt) {
  Prediction p = perturbed_windows(2.0, 0.3);
  RefineOptions o;
  o.mode = RefineMode::On;
  const nlohmann::json first = refine_poses_once(p, o);
  ASSERT_TRUE(first.is_object());
  EXPECT_EQ(first["mode"], "on");
  EXPECT_EQ(first["windows"].size(), static_cast<size_t>(p.num_windows()));
  const Eigen::Matrix4f after = p.frames[2].cam_to_world;
  EXPECT_EQ(refine_poses_once(p, o), first);  // recorded in the options: not run again
  EXPECT_EQ(p.frames[2].cam_to_world, after);
  EXPECT_EQ(nlohmann::json::parse(p.options)["pose_refinement"], first);
}

TEST(PoseRefine, ModeNamesParseAndOthersAreRefused) {
  EXPECT_EQ(parse_refine_mode("auto"), RefineMode::Auto);
  EXPECT_EQ(parse_refine_mode("on"), RefineMode::On);
  EXPECT_EQ(parse_refine_mode("off"), RefineMode::Off);
  EXPECT_THROW(parse_refine_mode("yes"), Error);
}

}  // namespace
}  // namespace lfg::pose
