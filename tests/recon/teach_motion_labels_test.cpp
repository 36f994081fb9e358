// Motion pseudo-labels of `lfg4d teach` (recon/teach/motion_labels.h) against the synthetic world's
// true moving objects, with the world's exact geometry and semantics as the teachers: what the rule
// and its optical-flow tracks get right, apart from any teacher's error.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <map>

#include "recon/error.h"
#include "recon/synth/world.h"
#include "recon/teach/motion_labels.h"

namespace lfg::teach {
namespace {

constexpr int kW = 224, kH = 126, kFrames = 6;

std::vector<PredictedFrame> synthetic_window(uint64_t seed, double hz) {
  SynthOptions o;
  o.seed = seed;
  o.hz = hz;
  o.frames = kFrames;
  o.width = kW;
  o.height = kH;
  o.threads = 1;
  const SynthWorld world(o);
  std::vector<PredictedFrame> out;
  for (int i = 0; i < kFrames; ++i) out.push_back(world.render_frame(i));
  return out;
}

double mean_distance(const std::vector<PredictedFrame>& window) {
  double sum = 0;
  size_t n = 0;
  for (const PredictedFrame& f : window)
    for (size_t p = 0; p + 2 < f.local_points.size(); p += 3)
      if (f.local_points[p + 2] > 0) {
        sum += Eigen::Vector3d(f.local_points[p], f.local_points[p + 1], f.local_points[p + 2]).norm();
        ++n;
      }
  return sum / n;
}

// The truth in this window, per object of the first frame: its pixel count there, whether the
// world flags it moving, and its true steps (the centroid of its visible world points, frame to
// frame) in units of the window's mean point distance.
struct TrueObject {
  size_t pixels = 0;
  bool flagged = false;
  std::vector<double> steps;
};

std::map<int32_t, TrueObject> true_objects(const std::vector<PredictedFrame>& w) {
  std::map<int32_t, TrueObject> out;
  for (size_t p = 0; p < w[0].instance.size(); ++p)
    if (w[0].instance[p] > 0) {
      TrueObject& o = out[w[0].instance[p]];
      ++o.pixels;
      o.flagged = w[0].motion[p] > 0.5f;
    }
  const double scale = mean_distance(w);
  for (auto& [id, o] : out)
    for (size_t t = 0; t + 1 < w.size(); ++t) {
      Eigen::Vector3d c[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      int n[2] = {0, 0};
      for (int j = 0; j < 2; ++j)
        for (size_t p = 0; p < w[t + j].instance.size(); ++p)
          if (w[t + j].instance[p] == id) {
            c[j] += Eigen::Vector3d(w[t + j].world_points[3 * p], w[t + j].world_points[3 * p + 1], w[t + j].world_points[3 * p + 2]);
            ++n[j];
          }
      if (n[0] && n[1]) o.steps.push_back((c[1] / n[1] - c[0] / n[0]).norm() / scale);
    }
  return out;
}

TEST(TeachMotionLabels, FindTheCarsThatMoveInTheWindowAndLeaveTheRestStill) {
  const MotionLabelOptions options;
  size_t clear_pixels = 0, clear_found = 0, other_labelled = 0, labelled_total = 0;
  for (uint64_t seed : {3u, 7u, 11u})
    for (double hz : {5.0, 10.0}) {
      const std::vector<PredictedFrame> truth = synthetic_window(seed, hz);
      std::vector<PredictedFrame> labelled = truth;
      const MotionLabelReport r = label_motion(labelled, kW, kH, options);
      // Clearly moving in this window: a true step of twice the threshold on K_min steps, and
      // seen in all frames. (The world flags an object moving for the whole clip; some barely
      // move within one window, and those are no one's to find.)
      std::map<int32_t, bool> clear;
      for (const auto& [id, o] : true_objects(truth)) {
        int fast = 0;
        for (double s : o.steps) fast += s > 2 * options.threshold;
        clear[id] = o.flagged && fast >= options.min_moving_steps && o.steps.size() + 1 == truth.size();
      }
      size_t found = 0, pixels = 0, stray = 0, total = 0;
      for (size_t p = 0; p < truth[0].instance.size(); ++p) {
        const bool l = labelled[0].motion[p] > 0.5f;
        const auto it = clear.find(truth[0].instance[p]);
        const bool is_clear = it != clear.end() && it->second;
        pixels += is_clear;
        found += is_clear && l;
        stray += l && truth[0].motion[p] < 0.5f;  // labelled moving, truly still
        total += l;
      }
      std::printf("seed %llu at %.0f Hz: %d instances, %d dynamic; clearly moving pixels %zu, found %zu; labelled %zu, truly still %zu\n",
                  static_cast<unsigned long long>(seed), hz, r.instances, r.dynamic, pixels, found, total, stray);
      clear_pixels += pixels;
      clear_found += found;
      other_labelled += stray;
      labelled_total += total;
    }
  ASSERT_GT(clear_pixels, 500u);
  // Measured: 0.88 of the clearly moving pixels found (1880 of 2135); 0.09 of the labelled pixels
  // truly still (303 of 3311: the outlines of parked cars that touch a moving one at one depth).
  EXPECT_GT(double(clear_found) / clear_pixels, 0.8);
  EXPECT_LT(double(other_labelled) / labelled_total, 0.15);
}

TEST(TeachMotionLabels, WithoutMovingObjectsNothingIsLabelled) {
  std::vector<PredictedFrame> window = synthetic_window(3, 10);
  for (PredictedFrame& f : window) {  // every vehicle and person becomes background: no instances
    for (size_t p = 0; p < f.instance.size(); ++p)
      for (int c : {1, 2}) {
        f.semantics[p * 7 + 6] += f.semantics[p * 7 + c];
        f.semantics[p * 7 + c] = 0;
      }
  }
  const MotionLabelReport r = label_motion(window, kW, kH);
  EXPECT_EQ(r.instances, 0);
  for (const PredictedFrame& f : window)
    for (float m : f.motion) ASSERT_EQ(m, 0.0f);
}

TEST(TeachMotionLabels, RefusesFramesWithoutTheirMaps) {
  std::vector<PredictedFrame> window = synthetic_window(3, 10);
  window[2].image.clear();
  EXPECT_THROW(label_motion(window, kW, kH), Error);
}

}  // namespace
}  // namespace lfg::teach
