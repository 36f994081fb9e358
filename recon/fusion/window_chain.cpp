#include "recon/fusion/window_chain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include <opencv2/core/utility.hpp>

#include "recon/error.h"


namespace lfg::fusion {
namespace {

std::string frame_range(const std::vector<const PredictedFrame*>& frames) {
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  for (const auto* f : frames)
    if (!f->is_future) {
      lo = std::min(lo, f->frame_index);
      hi = std::max(hi, f->frame_index);
    }
  if (lo > hi) return "no observed frames";
  return "frames " + std::to_string(lo) + ".." + std::to_string(hi);
}

// (frame of the earlier window, frame of the later window) pairs showing the same source frame.
std::vector<std::pair<const PredictedFrame*, const PredictedFrame*>> shared_frames(
    const std::vector<const PredictedFrame*>& prev, const std::vector<const PredictedFrame*>& next, bool prev_future) {
  std::map<int, const PredictedFrame*> by_index;
  for (const auto* f : prev)
    if (f->is_future == prev_future) by_index.emplace(f->frame_index, f);  // first prediction of a frame
  std::vector<std::pair<const PredictedFrame*, const PredictedFrame*>> out;
  for (const auto* f : next)
    if (!f->is_future)
      if (auto it = by_index.find(f->frame_index); it != by_index.end()) out.emplace_back(it->second, f);
  return out;
}

struct Correspondences {
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> weight, depth;
};

Correspondences collect(const Prediction& p, const std::vector<std::pair<const PredictedFrame*, const PredictedFrame*>>& pairs,
                        const Sim3& prev_to_world, FilteredFrames& filtered, const ChainOptions& o) {
  const size_t n = p.pixels();
  std::vector<std::vector<uint8_t>> usable(pairs.size());
  size_t total = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& [a, b] = pairs[k];
    const std::vector<uint8_t>& keep_a = filtered.keep(*a);
    const std::vector<uint8_t>& keep_b = filtered.keep(*b);
    auto& u = usable[k];
    u.resize(n);
    for (size_t i = 0; i < n; ++i) {
      bool ok = keep_a[i] && keep_b[i];
      if (ok && a->motion.size() == n) ok = !(a->motion[i] > o.max_motion);
      if (ok && b->motion.size() == n) ok = !(b->motion[i] > o.max_motion);
      u[i] = ok;
      total += ok;
    }
  }
  Correspondences c;
  const size_t stride = std::max<size_t>(1, (total + o.max_correspondences - 1) / std::max(o.max_correspondences, 1));
  c.src.reserve(total / stride + 1);
  c.dst.reserve(total / stride + 1);
  size_t seen = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& [a, b] = pairs[k];
    for (size_t i = 0; i < n; ++i) {
      if (!usable[k][i] || seen++ % stride != 0) continue;
      const Eigen::Vector3d wa(a->world_points[3 * i], a->world_points[3 * i + 1], a->world_points[3 * i + 2]);
      c.dst.push_back(prev_to_world(wa));
      c.src.emplace_back(b->world_points[3 * i], b->world_points[3 * i + 1], b->world_points[3 * i + 2]);
      const double ca = a->confidence.size() == n ? a->confidence[i] : 1.0;
      const double cb = b->confidence.size() == n ? b->confidence[i] : 1.0;
      c.weight.push_back(std::max(std::sqrt(std::max(ca, 0.0) * std::max(cb, 0.0)), 1e-6));
      c.depth.push_back(prev_to_world.scale * std::max<double>(a->local_points[3 * i + 2], 1e-9));
    }
  }
  return c;
}

const PredictedFrame* first_observed(const std::vector<const PredictedFrame*>& frames, bool last) {
  const PredictedFrame* out = nullptr;
  for (const auto* f : frames)
    if (!f->is_future && (!out || (last ? f->frame_index > out->frame_index : f->frame_index < out->frame_index))) out = f;
  return out;
}

// The shared frame is one camera: its rotation in both windows must agree, whatever the two windows'
// depths of it. A fit on its points alone turns a depth disagreement (a ground plane a little steeper
// in one window) into a rotation, which accumulates over a clip: kitti-seq1's 25 windows, with refined
// poses of a model whose depth varies between windows, turned 7.8 degrees end to end against the
// truth's 1.3, and 2.2 with this rule. So the rotation comes from the shared camera, the scale from the
// fit, and the translation is the per-axis median of what the points then leave over (tested by
// FusionChain.TheSharedCameraSetsTheRotationWhenDepthsDisagree).
// With the scale from the road, the translation is the shared camera's too: the two windows' depths of
// the shared frame disagree by what the road scale corrects, so the points' offsets are off by that
// much (kitti-seq1, the CamVid stage: 1.84 m ATE with the points' median, 0.84 m with the camera).
Sim3 lock_to_shared_camera(const Sim3& fit, const PredictedFrame& in_prev, const PredictedFrame& in_next,
                           const Sim3& prev_to_world, const Correspondences& c, bool translation_from_camera) {
  Sim3 prev = Sim3::from_matrix(prev_to_world.apply_to_pose(in_prev.cam_to_world));
  Sim3 next = Sim3::from_matrix(in_next.cam_to_world);
  Sim3 out;
  out.scale = fit.scale;
  out.rotation = prev.rotation * next.rotation.transpose();
  if (translation_from_camera) {
    out.translation = prev.translation - out.scale * (out.rotation * next.translation);
    return out;
  }
  std::array<std::vector<double>, 3> left;
  for (size_t i = 0; i < c.src.size(); ++i) {
    const Eigen::Vector3d d = c.dst[i] - out.scale * (out.rotation * c.src[i]);
    for (int k = 0; k < 3; ++k) left[k].push_back(d[k]);
  }
  for (int k = 0; k < 3; ++k) {
    auto mid = left[k].begin() + static_cast<ptrdiff_t>(left[k].size() / 2);
    std::nth_element(left[k].begin(), mid, left[k].end());
    out.translation[k] = *mid;
  }
  return out;
}

// The camera's height above the road in each frame the chain asks about, in its window's units (NaN
// where no plane is found): the first window's first observed frame and every observed frame a window
// shares with the one before. Each fit is the frame's own, so they all run at once, on every core.
using RoadPlanes = std::map<const PredictedFrame*, double>;
RoadPlanes fit_road_planes(const Prediction& p, FilteredFrames& filtered, const GroundOptions& o) {
  std::vector<const PredictedFrame*> asked;
  std::vector<const PredictedFrame*> prev;
  for (int w = 0; w < p.num_windows(); ++w) {
    const auto frames = p.window_frames(w);
    if (frames.empty() || !first_observed(frames, false)) continue;
    if (prev.empty()) asked.push_back(first_observed(frames, false));
    for (const auto& pair : shared_frames(prev, frames, false)) asked.push_back(pair.second);
    prev = frames;
  }
  std::vector<double> heights(asked.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(asked.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const GroundFit g = fit_ground(*asked[k], p.width, p.height, filtered.keep(*asked[k]), o);
      heights[k] = g.ok ? g.height : std::numeric_limits<double>::quiet_NaN();
    }
  });
  RoadPlanes out;
  for (size_t k = 0; k < asked.size(); ++k) out[asked[k]] = heights[k];
  return out;
}

// The median road height of the later window's shared frames (NaN when none has a road plane).
double shared_ground_height(const std::vector<std::pair<const PredictedFrame*, const PredictedFrame*>>& pairs,
                            const RoadPlanes& road) {
  std::vector<double> heights;
  for (const auto& pair : pairs)
    if (const double h = road.at(pair.second); std::isfinite(h)) heights.push_back(h);
  if (heights.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(heights.begin(), heights.end());
  return heights[heights.size() / 2];
}

// Moves every window by the rigid transform that makes the first observed camera of the first
// window the identity (the scale stays the model's), so the world frame is that camera's axes.
void to_first_camera_frame(const Prediction& p, ChainResult& r) {
  for (int w = 0; w < static_cast<int>(r.window_to_world.size()); ++w) {
    const auto frames = p.window_frames(w);
    const PredictedFrame* first = frames.empty() ? nullptr : first_observed(frames, false);
    if (!first) continue;
    Sim3 camera = Sim3::from_matrix(r.window_to_world[w].apply_to_pose(first->cam_to_world));
    camera.scale = 1;
    const Sim3 world_from_old = camera.inverse();
    for (size_t k = 0; k < r.window_to_world.size(); ++k) {
      r.window_to_world[k] = world_from_old * r.window_to_world[k];
      r.alignments[k].window_to_world = r.window_to_world[k].matrix();
    }
    return;
  }
}

}  // namespace

ChainScale parse_chain_scale(const std::string& text) {
  if (text == "overlap") return ChainScale::Overlap;
  if (text == "ground") return ChainScale::Ground;
  throw Error("unknown chain scale '" + text + "' (expected overlap or ground)");
}

std::string to_string(ChainScale scale) { return scale == ChainScale::Overlap ? "overlap" : "ground"; }

ChainResult chain_windows(const Prediction& p, const FilterOptions& filter, const ChainOptions& o) {
  FilteredFrames filtered(p, filter);
  return chain_windows(p, filtered, o);
}

ChainResult chain_windows(const Prediction& p, FilteredFrames& filtered, const ChainOptions& o) {
  if (p.frames.empty()) throw Error("the prediction holds no frames");
  const int windows = p.num_windows();
  ChainResult r;
  r.window_to_world.resize(windows);
  r.alignments.resize(windows);
  r.segment.assign(windows, 0);
  std::vector<const PredictedFrame*> prev;
  int prev_window = -1;
  const bool by_ground = o.scale == ChainScale::Ground;
  const RoadPlanes road = fit_road_planes(p, filtered, o.ground);
  std::vector<double> road_in_window(windows, std::numeric_limits<double>::quiet_NaN());  // window units
  double road_height = std::numeric_limits<double>::quiet_NaN();  // of the clip's camera, in world units
  for (int w = 0; w < windows; ++w) {
    auto frames = p.window_frames(w);
    WindowAlignment& a = r.alignments[w];
    a.window = w;
    if (frames.empty()) {
      r.warnings.push_back("window " + std::to_string(w) + " holds no frames; skipped");
      continue;
    }
    if (!first_observed(frames, false)) throw Error("window " + std::to_string(w) + " holds no observed frame");
    if (prev_window < 0) {  // the first window defines the world frame
      road_in_window[w] = road.at(first_observed(frames, false));
      if (by_ground) road_height = road_in_window[w];
      prev = frames;
      prev_window = w;
      continue;
    }
    const std::string who = "window " + std::to_string(w) + " (" + frame_range(frames) + ")";
    const Sim3& prev_to_world = r.window_to_world[prev_window];
    auto pairs = shared_frames(prev, frames, false);
    road_in_window[w] = shared_ground_height(pairs, road);
    Correspondences c;
    if (!pairs.empty()) c = collect(p, pairs, prev_to_world, filtered, o);
    bool on_observed = static_cast<int>(c.src.size()) >= o.min_correspondences;
    if (static_cast<int>(c.src.size()) < o.min_correspondences) {
      auto predicted = shared_frames(prev, frames, true);
      if (!predicted.empty()) {
        Correspondences cp = collect(p, predicted, prev_to_world, filtered, o);
        if (static_cast<int>(cp.src.size()) >= o.min_correspondences) {
          r.warnings.push_back(who + " shares no usable observed frame with window " + std::to_string(prev_window) +
                               "; chained on that window's predicted frames");
          c = std::move(cp);
          on_observed = false;  // predicted frames: their cameras are the model's guesses; the points decide
        }
      }
    }
    RobustFitResult fit;
    if (static_cast<int>(c.src.size()) >= o.min_correspondences) {
      RobustFitOptions fo = o.fit;
      fo.seed = o.fit.seed + static_cast<uint64_t>(w);
      fit = fit_sim3_robust(c.src, c.dst, c.weight, c.depth, fo);
      if (fit.ok && on_observed) {
        bool road_scaled = false;
        if (by_ground) {
          const double h = road_in_window[w];
          if (!std::isfinite(h))
            r.warnings.push_back(who + ": no road plane in its shared frames; its scale comes from the overlap");
          else if (!std::isfinite(road_height))
            road_height = fit.transform.scale * h;  // the first window had none: the first that has one sets it
          else {
            fit.transform.scale = road_height / h;
            road_scaled = true;
            ++r.ground_scaled;
          }
        }
        fit.transform =
            lock_to_shared_camera(fit.transform, *pairs.front().first, *pairs.front().second, prev_to_world, c, road_scaled);
      }
    }
    if (fit.ok) {
      r.window_to_world[w] = fit.transform;
      a.window_to_world = fit.transform.matrix();
      a.scale = fit.transform.scale;
      a.residual = fit.residual;
      a.correspondences = fit.correspondences;
      r.segment[w] = r.segment[prev_window];
    } else {
      const std::string why = who + (pairs.empty() ? " shares no frame with window " + std::to_string(prev_window) + " (" + frame_range(prev) + ")"
                                                   : " has only " + std::to_string(c.src.size()) +
                                                         " usable overlap pixels with window " + std::to_string(prev_window) +
                                                         " (need " + std::to_string(o.min_correspondences) + ")");
      if (!o.allow_gaps) throw Error(why + "; predict with overlapping windows, or pass --allow-gaps to start a new segment");
      // Continue the trajectory: the new window's first camera goes where the previous window's last one was.
      const PredictedFrame* last = first_observed(prev, true);
      const PredictedFrame* first = first_observed(frames, false);
      Sim3 cam_prev = Sim3::from_matrix(prev_to_world.apply_to_pose(last->cam_to_world));
      Sim3 cam_next = Sim3::from_matrix(first->cam_to_world);
      cam_prev.scale = cam_next.scale = 1;
      Sim3 scale_only;
      scale_only.scale = prev_to_world.scale;
      Sim3 t = cam_prev * scale_only * cam_next.inverse();
      r.window_to_world[w] = t;
      a.window_to_world = t.matrix();
      a.scale = t.scale;
      a.residual = std::numeric_limits<double>::quiet_NaN();
      a.correspondences = 0;
      r.segment[w] = r.segment[prev_window] + 1;
      r.warnings.push_back(why + "; started segment " + std::to_string(r.segment[w]) +
                           " continuing from the previous camera (relative placement unknown)");
    }
    prev = frames;
    prev_window = w;
  }
  to_first_camera_frame(p, r);
  r.road_heights.resize(windows);
  for (int w = 0; w < windows; ++w) r.road_heights[w] = road_in_window[w] * r.window_to_world[w].scale;
  return r;
}

}  // namespace lfg::fusion
