#include "recon/fusion/geometric_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "recon/fusion/object_regions.h"
#include "recon/fusion/rigid_flow.h"
#include "recon/fusion/road_contact_depth.h"
#include "recon/fusion/static_motion.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

// One frame's candidate objects.
struct FrameRegions {
  cv::Mat labels;                             // CV_32S: 1 + region index, 0 = none
  std::vector<std::vector<uint32_t>> pixels;  // per region, sorted
  std::vector<std::vector<float>> depth;      // per region pixel: the depth the residual uses
  std::vector<uint8_t> contact;               // per region: that depth is the road's
  std::vector<uint8_t> label;                 // per region: majority class
  float metres_per_unit = 0;                  // 0 without a road plane
};

constexpr float kFar = 1e4f;  // times a pixel's depth: as good as infinitely far, where only rotation moves it

FrameRegions regions_of(const AlignedFrame& a, const RoadPlane& plane, const GeometricMotionOptions& o) {
  FrameRegions r;
  r.labels = cv::Mat::zeros(a.height, a.width, CV_32S);
  if (a.labels.empty()) return r;
  for (auto& px : movable_regions(a.labels.data(), a.depth.data(), a.width, a.height, o.depth_jump, o.min_pixels)) {
    const int id = static_cast<int>(r.pixels.size()) + 1;
    std::array<int, kNumClasses> votes{};
    std::vector<float> depth(px.size());
    for (size_t p = 0; p < px.size(); ++p) {
      r.labels.at<int>(static_cast<int>(px[p])) = id;
      ++votes[a.labels[px[p]]];
      depth[p] = a.depth[px[p]];
    }
    const bool contact =
        o.road_contact && road_contact_depth(px, a.width, a.height, a.labels.data(), plane, a.intrinsics, depth) > 0;
    r.label.push_back(static_cast<uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin()));
    r.contact.push_back(contact);
    r.depth.push_back(std::move(depth));
    r.pixels.push_back(std::move(px));
  }
  if (plane.valid()) r.metres_per_unit = o.camera_height_m / plane.height;
  return r;
}

float median(std::vector<float> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Where each pixel of A lands in the next frame if the world stood still (RIGID): at its region's
// depth (the road's, where it has one), else its own; a pixel without a depth as if infinitely far.
cv::Mat static_guide(const AlignedFrame& a, const FrameRegions& r, const RigidFlow& rigid) {
  std::vector<float> depth = a.depth;
  for (size_t g = 0; g < r.pixels.size(); ++g)
    for (size_t p = 0; p < r.pixels[g].size(); ++p) depth[r.pixels[g][p]] = r.depth[g][p];
  std::vector<float> known;
  for (float z : depth)
    if (std::isfinite(z) && z > 0) known.push_back(z);
  const float far = kFar * (known.empty() ? 1.0f : median(known));
  cv::Mat guide(a.height, a.width, CV_32FC2);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const float z = depth[static_cast<size_t>(y) * a.width + x];
      Eigen::Vector2f to(static_cast<float>(x), static_cast<float>(y));
      rigid.target(to.x(), to.y(), std::isfinite(z) && z > 0 ? z : far, to);  // behind the camera: stays
      guide.at<cv::Vec2f>(y, x) = {to.x(), to.y()};
    }
  return guide;
}

// Pairs of FRAME's regions that touch (4-neighbours) and whose median depths differ by at most RATIO.
std::vector<std::pair<int, int>> touching_parts(const FrameRegions& r, float ratio) {
  std::vector<float> depth;
  for (const auto& d : r.depth) depth.push_back(median(d));
  std::vector<std::pair<int, int>> pairs;
  const int w = r.labels.cols, h = r.labels.rows;
  auto check = [&](int a, int b) {
    if (a <= 0 || b <= 0 || a == b) return;
    const float za = depth[a - 1], zb = depth[b - 1];
    if (za > 0 && zb > 0 && std::max(za, zb) <= ratio * std::min(za, zb)) pairs.push_back(std::minmax(a - 1, b - 1));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = r.labels.at<int>(y, x);
      if (x + 1 < w) check(l, r.labels.at<int>(y, x + 1));
      if (y + 1 < h) check(l, r.labels.at<int>(y + 1, x));
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

struct TrackSteps {
  std::vector<float> residual, speed;
  std::array<int, kNumClasses> votes{};
};

}  // namespace

GeometricMotionResult geometric_motion(int count, const std::function<AlignedFrame(int)>& frame,
                                       const FlowSource& flow, const std::vector<double>& times,
                                       const GeometricMotionOptions& o) {
  GeometricMotionResult result;
  result.moving.resize(count);
  if (count == 0) return result;
  RoadPlane last_plane;  // a frame without a road plane of its own takes the last one (one camera, one height)
  auto load = [&](int k, AlignedFrame& a, FrameRegions& r) {
    a = frame(k);
    const GroundFit fit = fit_ground(*a.source, a.width, a.height, a.keep, o.ground);
    if (fit.ok)
      last_plane = {fit.normal.cast<float>(), static_cast<float>(fit.height * a.scale)};
    else
      ++result.frames_without_road;
    r = regions_of(a, last_plane, o);
  };
  std::vector<std::vector<std::vector<uint32_t>>> pixels(count);  // per frame, per region
  std::vector<std::vector<int>> track_of(count);                  // per frame, per region
  std::vector<std::vector<std::pair<int, int>>> touching(count);  // per frame, regions of one object (touching_parts)
  std::vector<TrackSteps> steps;
  // Frame K's regions that no region of the frame before followed into start tracks of their own.
  auto add_frame = [&](int k, const AlignedFrame& a, const FrameRegions& r) {
    for (size_t i = 0; i < r.pixels.size(); ++i) {
      int& t = track_of[k][i];
      if (t < 0) {
        t = static_cast<int>(result.tracks.size());
        result.tracks.emplace_back();
        result.tracks.back().id = t;
        result.tracks.back().first_frame = a.source->frame_index;
        steps.emplace_back();
      }
      result.tracks[t].last_frame = a.source->frame_index;
      ++result.tracks[t].frames;
      steps[t].votes[r.label[i]] += static_cast<int>(r.pixels[i].size());
    }
  };

  AlignedFrame cur, next;
  FrameRegions cur_r, next_r;
  load(0, cur, cur_r);
  track_of[0].assign(cur_r.pixels.size(), -1);
  add_frame(0, cur, cur_r);
  for (int k = 0; k + 1 < count; ++k) {
    load(k + 1, next, next_r);
    track_of[k + 1].assign(next_r.pixels.size(), -1);
    Eigen::Matrix4f motion = RigidFlow::motion(cur, next);
    const FlowField f = flow(k, static_guide(cur, cur_r, RigidFlow(motion, cur.intrinsics, next.intrinsics)));
    if (o.static_motion) solve_static_motion(cur, next.intrinsics, f, last_plane, motion);
    const RigidFlow rigid(motion, cur.intrinsics, next.intrinsics);
    const float dt = static_cast<float>(times[k + 1] - times[k]);
    struct Link { int landed, from, to; };
    std::vector<Link> links;
    for (size_t r = 0; r < cur_r.pixels.size(); ++r) {
      std::vector<float> residual, speed;
      std::map<int, int> landed;  // next frame's region -> flowed pixels that land in it
      const std::vector<uint32_t>& px = cur_r.pixels[r];
      for (size_t p = 0; p < px.size(); ++p) {
        const int x = static_cast<int>(px[p] % cur.width), y = static_cast<int>(px[p] / cur.width);
        if (!f.valid.at<uint8_t>(y, x)) continue;
        const cv::Vec2f d = f.flow.at<cv::Vec2f>(y, x);
        const Eigen::Vector2f seen(x + d[0], y + d[1]);
        const int xi = static_cast<int>(std::lround(seen.x())), yi = static_cast<int>(std::lround(seen.y()));
        if (xi >= 0 && yi >= 0 && xi < next.width && yi < next.height)
          if (const int l = next_r.labels.at<int>(yi, xi); l > 0) ++landed[l - 1];
        const float z = cur_r.depth[r][p];
        Eigen::Vector2f still, far;
        if (!rigid.target(static_cast<float>(x), static_cast<float>(y), z, still) ||
            !rigid.target(static_cast<float>(x), static_cast<float>(y), kFar * z, far))
          continue;
        // What no depth error within depth_tolerance explains: the residual less its part along the
        // flow that the camera's travel makes (a nearer or farther point streams faster or slower).
        const Eigen::Vector2f travel = still - far, off = seen - still;
        const float along = travel.squaredNorm() > 0 ? off.dot(travel) / travel.squaredNorm() : 0.0f;
        const float e = (off - std::clamp(along, -o.depth_tolerance, o.depth_tolerance) * travel).norm();
        residual.push_back(e);
        speed.push_back(e * z / (cur.intrinsics.fx * dt) * cur_r.metres_per_unit);
      }
      const int t = track_of[k][r];
      // Too few pixels with usable flow say nothing about the step (a region sliding out of view).
      if (residual.size() * 4 >= px.size() && dt > 0) {
        steps[t].residual.push_back(median(residual));
        steps[t].speed.push_back(median(speed));
        result.tracks[t].contact_steps += cur_r.contact[r];
      }
      for (const auto& [to, hits] : landed)
        if (hits >= o.link_share * static_cast<float>(residual.size())) links.push_back({hits, static_cast<int>(r), to});
    }
    // One region follows into one: the links that most pixels agree on first.
    std::sort(links.begin(), links.end(), [](const Link& a, const Link& b) { return a.landed > b.landed; });
    std::vector<uint8_t> followed(cur_r.pixels.size(), 0);
    for (const Link& l : links)
      if (!followed[l.from] && track_of[k + 1][l.to] < 0) {
        followed[l.from] = 1;
        track_of[k + 1][l.to] = track_of[k][l.from];
      }
    add_frame(k + 1, next, next_r);
    touching[k] = touching_parts(cur_r, o.part_depth_ratio);
    pixels[k] = std::move(cur_r.pixels);
    std::swap(cur, next);
    std::swap(cur_r, next_r);
  }
  touching[count - 1] = touching_parts(cur_r, o.part_depth_ratio);
  pixels[count - 1] = std::move(cur_r.pixels);

  for (size_t t = 0; t < result.tracks.size(); ++t) {
    MotionTrack& track = result.tracks[t];
    track.steps = static_cast<int>(steps[t].residual.size());
    track.label = static_cast<uint8_t>(std::max_element(steps[t].votes.begin(), steps[t].votes.end()) - steps[t].votes.begin());
    track.residual_px = median(steps[t].residual);
    track.speed_mps = median(steps[t].speed);
    // A track of fewer than min_steps steps needs that much more: its floors times min_steps / steps.
    const float need = track.steps > 0 ? std::max(1.0f, static_cast<float>(o.min_steps) / track.steps) : 0.0f;
    track.moving = track.steps > 0 && track.residual_px > need * o.min_residual_px && track.speed_mps > need * o.min_speed_mps;
  }
  // Moving tracks whose regions touch, at like depths, in at least half of the frames both are seen
  // in are parts of one object: the depth cut split a car (its side from its back, its wheels from its
  // body), and each part got a track of its own. They become one object under the first track's number.
  std::vector<int> root(result.tracks.size());
  for (size_t t = 0; t < root.size(); ++t) root[t] = static_cast<int>(t);
  auto find = [&](int t) {
    while (root[t] != t) t = root[t] = root[root[t]];
    return t;
  };
  std::map<std::pair<int, int>, std::pair<int, int>> together;  // track pair -> (frames touching, frames both seen)
  for (int k = 0; k < count; ++k) {
    std::vector<int> seen;
    for (int t : track_of[k])
      if (result.tracks[t].moving) seen.push_back(t);
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    for (size_t i = 0; i < seen.size(); ++i)
      for (size_t j = i + 1; j < seen.size(); ++j) ++together[{seen[i], seen[j]}].second;
    std::vector<std::pair<int, int>> pairs;
    for (const auto& [a, b] : touching[k]) {
      const int ta = track_of[k][a], tb = track_of[k][b];
      if (ta != tb && result.tracks[ta].moving && result.tracks[tb].moving) pairs.push_back(std::minmax(ta, tb));
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& pair : pairs) ++together[pair].first;
  }
  for (const auto& [pair, n] : together)
    if (n.first > 0 && 2 * n.first >= n.second) {
      const int a = find(pair.first), b = find(pair.second);
      root[std::max(a, b)] = std::min(a, b);
    }
  for (int k = 0; k < count; ++k) {
    std::map<int, size_t> slot;  // object -> its region in result.moving[k]
    for (size_t r = 0; r < pixels[k].size(); ++r) {
      if (!result.tracks[track_of[k][r]].moving) continue;
      const int object = find(track_of[k][r]);
      auto [it, fresh] = slot.emplace(object, result.moving[k].size());
      if (fresh) {
        result.moving[k].push_back({object, std::move(pixels[k][r])});
        continue;
      }
      std::vector<uint32_t>& merged = result.moving[k][it->second].pixels;
      merged.insert(merged.end(), pixels[k][r].begin(), pixels[k][r].end());
      std::sort(merged.begin(), merged.end());
    }
  }
  for (size_t t = 0; t < root.size(); ++t) result.tracks[t].part_of = find(static_cast<int>(t));
  return result;
}

}  // namespace lfg::fusion
