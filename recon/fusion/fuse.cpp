#include "recon/fusion/fuse.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <optional>

#include "recon/error.h"
#include "recon/fusion/aligned_frame.h"
#include "recon/fusion/dense_flow.h"
#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/metric_scale.h"
#include "recon/fusion/sky_map.h"
#include "recon/fusion/voxel_grid.h"
#include "recon/gray_image.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

constexpr uint8_t kGrey[3] = {128, 128, 128};
constexpr uint8_t kUnknownLabel = static_cast<uint8_t>(SemanticClass::Background);

std::string frame_name(const PredictedFrame& f) {
  return "frame " + std::to_string(f.frame_index) + " of window " + std::to_string(f.window) + (f.is_future ? " (predicted)" : "");
}

const uint8_t* rgb_of(const PredictedFrame& f, size_t i) { return f.image.empty() ? kGrey : &f.image[3 * i]; }
uint8_t label_of(const AlignedFrame& a, size_t i) { return a.labels.empty() ? kUnknownLabel : a.labels[i]; }
float confidence_of(const PredictedFrame& f, size_t i) { return f.confidence.empty() ? 1.0f : f.confidence[i]; }

// The observed frames to fuse: each source frame once, from the earliest window holding it, by time.
std::vector<const PredictedFrame*> observed_frames(const Prediction& p) {
  std::map<int, const PredictedFrame*> first;
  for (const auto& f : p.frames)
    if (!f.is_future) {
      auto it = first.find(f.frame_index);
      if (it == first.end() || f.window < it->second->window) first[f.frame_index] = &f;
    }
  std::vector<const PredictedFrame*> out;
  for (const auto& [index, f] : first) out.push_back(f);
  std::stable_sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->time < b->time; });
  return out;
}

// The median depth of the pixels fusion keeps (the filter's verdict: one confidence rule for everything).
float median_depth(const Prediction& p, const std::vector<const PredictedFrame*>& frames, const ChainResult& chain,
                   FilteredFrames& filtered) {
  std::vector<float> depths;
  const size_t n = p.pixels();
  const size_t step = std::max<size_t>(1, n * frames.size() / 200000);
  for (const auto* f : frames) {
    const float s = static_cast<float>(chain.window_to_world[f->window].scale);
    const std::vector<uint8_t>& keep = filtered.keep(*f);
    for (size_t i = 0; i < n; i += step)
      if (keep[i]) depths.push_back(f->local_points[3 * i + 2] * s);
  }
  if (depths.empty()) return 0;
  auto mid = depths.begin() + static_cast<long>(depths.size() / 2);
  std::nth_element(depths.begin(), mid, depths.end());
  return *mid;
}

SceneCamera camera_of(const Prediction& p, const AlignedFrame& a) {
  const PredictedFrame& f = *a.source;
  SceneCamera c;
  c.window = f.window;
  c.frame_index = f.frame_index;
  c.time = f.time;
  c.is_future = f.is_future;
  c.predicted_from = f.predicted_from;
  c.cam_to_world = a.cam_to_world;
  c.intrinsics = a.intrinsics;
  c.width = p.width;
  c.height = p.height;
  if (!f.image.empty() && !f.is_future)
    c.image = cv::Mat(p.height, p.width, CV_8UC3, const_cast<uint8_t*>(f.image.data())).clone();
  return c;
}

// Moving pixels of one frame: clusters (as tracker input, world frame) and the frame's point set.
struct MovingPart {
  std::vector<ObservedObject> objects;
  std::vector<PointCloud> clouds;  // per object, voxel-downsampled, then the unclustered rest
};

// KNOWN: the geometric method's moving regions of the frame (or null), each an object already, with its
// identity over the clip; the rest of the moving pixels (the motion head's) are clustered.
MovingPart moving_part(const AlignedFrame& a, const std::vector<uint8_t>& moving, float voxel, const ClusterOptions& co,
                       const std::vector<GeometricMotionResult::Region>* known) {
  const PredictedFrame& f = *a.source;
  FrameGeometry g{a.width, a.height, a.world.data(), a.depth.data(), a.labels.empty() ? nullptr : a.labels.data()};
  std::vector<uint8_t> clustered(a.pixels(), 0);
  std::vector<Cluster> clusters;
  std::vector<int> identity;
  for (const auto& region : known ? *known : std::vector<GeometricMotionResult::Region>{}) {
    Cluster c;
    for (uint32_t i : region.pixels)
      if (moving[i] && !clustered[i]) c.pixels.push_back(i), clustered[i] = 1;
    if (c.pixels.empty()) continue;
    describe_cluster(g, c);
    clusters.push_back(std::move(c));
    identity.push_back(region.track);
  }
  std::vector<uint8_t> rest(moving);
  for (size_t i = 0; i < rest.size(); ++i) rest[i] = rest[i] && !clustered[i];
  for (auto& c : cluster_pixels(g, rest, co)) {
    for (uint32_t i : c.pixels) clustered[i] = 1;
    clusters.push_back(std::move(c));
    identity.push_back(-1);
  }
  MovingPart part;
  for (size_t k = 0; k < clusters.size(); ++k) {
    const Cluster& c = clusters[k];
    ObservedObject o;
    o.centroid = c.centroid;
    o.radius = c.radius;
    o.label = c.label;
    o.identity = identity[k];
    o.points.reserve(c.pixels.size());
    VoxelGrid grid(voxel);
    for (uint32_t i : c.pixels) {
      const Eigen::Map<const Eigen::Vector3f> p(&a.world[3 * i]);
      std::array<uint8_t, 3> rgb;
      std::copy_n(rgb_of(f, i), 3, rgb.begin());
      o.points.push_back(p, rgb, label_of(a, i), confidence_of(f, i));
      grid.add(&a.world[3 * i], rgb_of(f, i), label_of(a, i), confidence_of(f, i));
    }
    part.objects.push_back(std::move(o));
    part.clouds.push_back(grid.to_cloud());
  }
  VoxelGrid rest_grid(voxel);
  for (size_t i = 0; i < a.pixels(); ++i)
    if (moving[i] && !clustered[i]) rest_grid.add(&a.world[3 * i], rgb_of(f, i), label_of(a, i), confidence_of(f, i));
  part.clouds.push_back(rest_grid.to_cloud());
  return part;
}

DynamicFrame dynamic_frame(const PredictedFrame& f, const MovingPart& part, const std::vector<int>& track_of) {
  DynamicFrame d;
  d.frame_index = f.frame_index;
  d.time = f.time;
  d.is_future = f.is_future;
  d.predicted_from = f.predicted_from;
  for (size_t k = 0; k < part.clouds.size(); ++k) {
    const PointCloud& c = part.clouds[k];
    const int track = k < track_of.size() ? track_of[k] : -1;
    for (size_t i = 0; i < c.size(); ++i) {
      d.points.push_back(c.position[i], c.color[i], c.label[i], c.confidence[i], c.observations[i], c.frame_count[i]);
      d.instance.push_back(track);
    }
  }
  return d;
}

// The share of the observed frames' kept vehicle pixels that are moving, and of the other kept pixels.
struct MovingShares {
  size_t vehicle = 0, vehicle_moving = 0, other = 0, other_moving = 0;
  void add(const AlignedFrame& a, const std::vector<uint8_t>& moving) {
    for (size_t i = 0; i < a.pixels(); ++i) {
      if (!a.keep[i]) continue;
      const bool v = a.labels[i] == static_cast<uint8_t>(SemanticClass::Vehicle);
      (v ? vehicle : other)++;
      (v ? vehicle_moving : other_moving) += moving[i];
    }
  }
  void report(FuseReport& r) const {
    if (vehicle) r.moving_vehicle_share = static_cast<double>(vehicle_moving) / static_cast<double>(vehicle);
    if (other) r.moving_other_share = static_cast<double>(other_moving) / static_cast<double>(other);
  }
};

}  // namespace

void validate_prediction(const Prediction& p) {
  if (p.frames.empty()) throw Error("the prediction holds no frames");
  if (p.width <= 0 || p.height <= 0)
    throw Error("the prediction has no image size (" + std::to_string(p.width) + "x" + std::to_string(p.height) + ")");
  const size_t n = p.pixels();
  for (const auto& f : p.frames) {
    auto check = [&](size_t have, size_t want, const char* what, bool optional) {
      if ((optional && have == 0) || have == want) return;
      throw Error(frame_name(f) + ": " + what + " has " + std::to_string(have) + " values, expected " + std::to_string(want));
    };
    check(f.local_points.size(), 3 * n, "local_points", false);
    check(f.world_points.size(), 3 * n, "world_points", false);
    check(f.confidence.size(), n, "confidence", true);
    check(f.semantics.size(), n * kNumClasses, "semantics", true);
    check(f.motion.size(), n, "motion", true);
    check(f.image.size(), 3 * n, "image", true);
  }
}

Scene4D fuse_prediction(const Prediction& p, const FuseOptions& o, FuseReport* report_out) {
  validate_prediction(p);
  if (o.hold_out_every < 0 || o.hold_out_every == 1)
    throw Error("hold-out: every " + std::to_string(o.hold_out_every) + "-th frame cannot be held out (0 for none, or 2 or more)");
  FuseReport report;
  FilteredFrames filtered(p, o.filter);
  filtered.filter_all(o.fuse_future);  // every frame is used, and the masks are then read from two threads
  const ChainResult chain = chain_windows(p, filtered, o.chain);
  report.warnings = chain.warnings;
  report.chain_scale = to_string(o.chain.scale);
  report.ground_scaled_windows = chain.ground_scaled;
  report.segments = chain.segment.empty() ? 1 : *std::max_element(chain.segment.begin(), chain.segment.end()) + 1;

  const auto observed = observed_frames(p);
  // Holding out frame K, 2K, ... of fewer than K frames holds out none, and `eval --photometric` would
  // then quietly give the consistency score instead of the held-out one that was asked for.
  if (o.hold_out_every > static_cast<int>(observed.size()))
    throw Error("hold-out: every " + std::to_string(o.hold_out_every) + "-th frame holds out none of the " +
                std::to_string(observed.size()) + " observed frames (--hold-out at most " +
                std::to_string(observed.size()) + ", or 0 for none)");
  if (observed.empty()) throw Error("the prediction holds no observed frame");
  Scene4D scene;
  scene.windows = chain.alignments;
  for (auto& w : scene.windows) w.segment = chain.segment[w.window];
  scene.voxel_size = o.voxel_size;
  if (!(scene.voxel_size > 0)) {
    const float median = median_depth(p, observed, chain, filtered);
    if (!(median > 0)) throw Error("the prediction holds no usable pixel (every depth is non-finite, non-positive or below the confidence threshold)");
    scene.voxel_size = o.voxel_fraction * median;
  }
  scene.has_semantics = std::all_of(observed.begin(), observed.end(), [](auto* f) { return f->has_semantics(); });
  const bool head = std::all_of(observed.begin(), observed.end(), [](auto* f) { return f->has_motion(); });
  const bool images = std::all_of(observed.begin(), observed.end(), [](auto* f) { return !f->image.empty(); });
  const bool geometry_possible = scene.has_semantics && images;
  MotionSource source = o.motion;
  if (source == MotionSource::Geometric && !geometry_possible)
    throw Error(std::string("geometric motion needs every observed frame's ") + (scene.has_semantics ? "image" : "semantics") +
                " (its vehicle and person regions are the candidates; --motion model or none)");
  // Model and both take what the prediction has: a plain pi3 (no motion head, no semantics) fuses as static.
  if (source == MotionSource::Both && !(head && geometry_possible))
    source = head ? MotionSource::Model : geometry_possible ? MotionSource::Geometric : MotionSource::None;
  if (source == MotionSource::Model && !head) source = MotionSource::None;
  if (source == MotionSource::None && o.motion != MotionSource::None)
    report.warnings.push_back("nothing moves: the prediction has no motion maps" +
                              std::string(o.motion == MotionSource::Both ? ", nor the semantics and images geometric motion needs" : ""));
  const bool use_head = source == MotionSource::Model || source == MotionSource::Both;
  const bool use_geometry = source == MotionSource::Geometric || source == MotionSource::Both;
  scene.has_motion = source != MotionSource::None;
  report.motion_source = to_string(source);

  auto align = [&](const PredictedFrame& f) {
    return align_frame(f, p.width, p.height, chain.window_to_world[f.window], filtered.keep(f));
  };
  const size_t n = p.pixels();
  using Regions = std::vector<GeometricMotionResult::Region>;
  // Which of a frame's pixels are moving, into MOVING (each loop below has its own): the head's, and
  // REGIONS (the geometric method's moving objects in the frame, or null).
  auto moving_mask = [&](const AlignedFrame& a, const Regions* regions, std::vector<uint8_t>& moving) {
    moving.assign(n, 0);
    const PredictedFrame& f = *a.source;
    if (use_head && f.has_motion())
      for (size_t i = 0; i < n; ++i) moving[i] = a.keep[i] && f.motion[i] > o.chain.max_motion;
    if (regions)
      for (const auto& r : *regions)
        for (uint32_t i : r.pixels) moving[i] = moving[i] || a.keep[i];
  };
  // A frame's kept, still pixels into GRID; returns how many lay beyond the grid's range.
  auto fuse_static = [&](VoxelGrid& grid, const AlignedFrame& a, const std::vector<uint8_t>& moving) {
    const PredictedFrame& f = *a.source;
    size_t out_of_grid = 0;
    grid.begin_frame();
    for (size_t i = 0; i < n; ++i)
      if (a.keep[i] && !moving[i])
        if (!grid.add(&a.world[3 * i], rgb_of(f, i), label_of(a, i), confidence_of(f, i))) ++out_of_grid;
    return out_of_grid;
  };

  // The predicted frames fill a grid of their own, beside the observed frames' (both cores at work);
  // only matching their moving objects to the observed tracks waits for the observed frames.
  struct FuturePart {
    const PredictedFrame* frame;
    SceneCamera camera;
    std::optional<MovingPart> part;  // when it has moving pixels
  };
  struct FutureFusion {
    std::vector<FuturePart> frames;
    PointCloud cloud;
    FilterCounts counts;
    size_t out_of_grid = 0;
  };
  std::future<FutureFusion> future_fusion;
  if (o.fuse_future)
    future_fusion = std::async(std::launch::async, [&] {
      FutureFusion out;
      VoxelGrid predicted(scene.voxel_size);
      std::vector<uint8_t> moving;
      for (const auto& f : p.frames) {
        if (!f.is_future) continue;
        const AlignedFrame a = align(f);
        out.counts += filtered.counts(f);
        moving_mask(a, nullptr, moving);  // the flow of predicted frames is not observed: only the head's
        out.out_of_grid += fuse_static(predicted, a, moving);
        FuturePart entry{&f, camera_of(p, a), std::nullopt};
        if (std::count(moving.begin(), moving.end(), 1) > 0)
          entry.part = moving_part(a, moving, scene.voxel_size, o.clusters, nullptr);
        out.frames.push_back(std::move(entry));
      }
      out.cloud = predicted.to_cloud();
      return out;
    });

  auto held_out = [&](size_t k) {
    return o.hold_out_every >= 2 && k % o.hold_out_every == static_cast<size_t>(o.hold_out_every - 1);
  };
  // The geometric method beside the predicted frames' fusion: flow between every two observed frames
  // that are not held out (a held-out frame's image decides nothing in the scene, not even what moves).
  GeometricMotionResult geometric;
  std::vector<int> geometric_index(observed.size(), -1);  // observed frame -> its place in `geometric`
  if (use_geometry) {
    std::vector<const PredictedFrame*> used;
    std::vector<double> times;
    for (size_t k = 0; k < observed.size(); ++k)
      if (!held_out(k)) {
        geometric_index[k] = static_cast<int>(used.size());
        used.push_back(observed[k]);
        times.push_back(observed[k]->time);
      }
    auto flow = [&](int k, const cv::Mat& guide) {
      return guided_flow(gray_image(*used[k], p.width, p.height), gray_image(*used[k + 1], p.width, p.height),
                         guide, o.geometric.max_flow_error);
    };
    geometric = geometric_motion(static_cast<int>(used.size()), [&](int k) { return align(*used[k]); }, flow,
                                 times, o.geometric);
    report.motion_tracks = geometric.tracks;
  }

  VoxelGrid statics(scene.voxel_size);
  statics.reserve(n);  // about one frame's pixels: the first frame alone makes nearly that many voxels
  ObjectTracker tracker(scene.voxel_size, o.tracking);
  std::optional<SkyMapBuilder> sky;  // sized by the first frame's camera
  std::vector<uint8_t> moving;
  MovingShares shares;
  for (size_t k = 0; k < observed.size(); ++k) {
    const FilterCounts& counts = filtered.counts(*observed[k]);
    const AlignedFrame a = align(*observed[k]);
    if (counts.kept == 0) report.warnings.push_back(frame_name(*observed[k]) + ": no usable pixel (" + counts.summary() + ")");
    report.observed += counts;
    scene.cameras.push_back(camera_of(p, a));
    if (held_out(k)) {
      scene.cameras.back().held_out = true;
      ++report.held_out_frames;
      continue;
    }
    if (!a.labels.empty() && !observed[k]->image.empty() && a.intrinsics.valid()) {
      if (!sky) sky.emplace(a.intrinsics);
      sky->add(observed[k]->image.data(), a.labels.data(), a.width, a.height, a.intrinsics, a.cam_to_world);
    }
    const Regions* regions = geometric_index[k] >= 0 ? &geometric.moving[geometric_index[k]] : nullptr;
    moving_mask(a, regions, moving);
    report.out_of_grid += fuse_static(statics, a, moving);
    const size_t moving_count = static_cast<size_t>(std::count(moving.begin(), moving.end(), 1));
    report.moving_pixels += moving_count;
    if (!a.labels.empty()) shares.add(a, moving);
    if (moving_count == 0) continue;
    const MovingPart part = moving_part(a, moving, scene.voxel_size, o.clusters, regions);
    const auto track_of = tracker.add_frame(observed[k]->frame_index, observed[k]->time, part.objects);
    scene.dynamic_frames.push_back(dynamic_frame(*observed[k], part, track_of));
  }
  report.observed_frames = static_cast<int>(observed.size());
  shares.report(report);
  // (On a throw, future_fusion's destructor waits for the predicted frames' thread.)
  if (report.observed.kept == 0) throw Error("the prediction holds no usable pixel: " + report.observed.summary());

  if (future_fusion.valid()) {
    FutureFusion fused = future_fusion.get();
    report.future = fused.counts;
    report.out_of_grid += fused.out_of_grid;
    for (FuturePart& entry : fused.frames) {
      const PredictedFrame& f = *entry.frame;
      ++report.future_frames;
      scene.cameras.push_back(std::move(entry.camera));
      if (!entry.part) continue;
      std::vector<int> track_of;
      for (const auto& obj : entry.part->objects) {
        track_of.push_back(tracker.match(obj.centroid, obj.radius, f.time));
        if (track_of.back() >= 0) tracker.add_predicted(track_of.back(), f.frame_index, f.time, f.predicted_from, obj);
      }
      scene.dynamic_frames.push_back(dynamic_frame(f, *entry.part, track_of));
    }
    scene.predicted_cloud = std::move(fused.cloud);
  }
  scene.static_cloud = statics.to_cloud();
  if (sky) scene.sky = sky->finish();

  std::vector<int> instance_of_track;
  scene.instances = tracker.instances(instance_of_track);
  for (auto& d : scene.dynamic_frames)
    for (auto& id : d.instance) id = id >= 0 ? instance_of_track[id] : -1;

  auto order = [](double t, bool future, int from) { return std::make_tuple(t, future, from); };
  std::stable_sort(scene.cameras.begin(), scene.cameras.end(), [&](const SceneCamera& a, const SceneCamera& b) {
    return order(a.time, a.is_future, a.predicted_from) < order(b.time, b.is_future, b.predicted_from);
  });
  std::stable_sort(scene.dynamic_frames.begin(), scene.dynamic_frames.end(), [&](const DynamicFrame& a, const DynamicFrame& b) {
    return order(a.time, a.is_future, a.predicted_from) < order(b.time, b.is_future, b.predicted_from);
  });
  if (p.kind == Prediction::Kind::GroundTruth) {
    scene.metres_per_unit = 1;
    scene.scale_from = "ground truth";
  } else if (o.camera_height > 0) {
    const double h = camera_road_height(chain);
    if (std::isfinite(h) && h > 0) {
      report.road_height = h;
      scale_scene(scene, o.camera_height / h);
      scene.metres_per_unit = 1;
      char from[160];
      std::snprintf(from, sizeof from, "%s: the camera %.3g m above the road", o.camera_height_from.c_str(), o.camera_height);
      scene.scale_from = from;
    } else {
      report.warnings.push_back("no road plane in any window: the scene stays in the model's units, not metres");
    }
  }
  report.filtered_frames = filtered.filtered();
  report.filter_requests = filtered.requests();
  if (report.out_of_grid > 0)
    report.warnings.push_back(std::to_string(report.out_of_grid) + " points lay beyond the voxel grid's range and were dropped");
  if (report_out) *report_out = std::move(report);
  return scene;
}

}  // namespace lfg::fusion
