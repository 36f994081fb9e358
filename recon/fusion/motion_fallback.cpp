#include "recon/fusion/motion_fallback.h"

#include <algorithm>
#include <map>

#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

struct Region {
  int frame = 0;
  std::vector<uint32_t> pixels;
  Eigen::Vector3f centroid;
  float radius = 0, depth = 0;
};

bool movable(uint8_t label) { return can_move(static_cast<SemanticClass>(label)); }

// Pixels of `cur` whose point has left: a neighbouring frame sees a surface behind it.
std::vector<uint8_t> candidates(const AlignedFrame& cur, const std::vector<const AlignedFrame*>& neighbours, float rtol) {
  const size_t n = cur.pixels();
  std::vector<uint8_t> mask(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (!cur.keep[i] || (!cur.labels.empty() && !movable(cur.labels[i]))) continue;
    const Eigen::Map<const Eigen::Vector3f> p(&cur.world[3 * i]);
    for (const AlignedFrame* s : neighbours) {
      uint32_t j;
      float z;
      if (s->project(p, j, z) && s->keep[j] && s->depth[j] > z * (1 + rtol)) {
        mask[i] = 1;
        break;
      }
    }
  }
  return mask;
}

// Grows a dynamic region from its flagged pixels (often only the bands where background was covered
// or uncovered) to the whole object: 4-neighbours linked in 3D, of a movable class when semantics
// exist, else within 1.5 region radii of its centroid (so growth does not run along the road).
void grow(const AlignedFrame& a, const Region& seed, float link_rtol, std::vector<uint8_t>& mask) {
  std::vector<uint32_t> stack(seed.pixels.begin(), seed.pixels.end());
  for (uint32_t i : stack) mask[i] = 1;
  const float reach2 = 2.25f * seed.radius * seed.radius;
  auto point = [&](uint32_t i) { return Eigen::Map<const Eigen::Vector3f>(&a.world[3 * i]); };
  while (!stack.empty()) {
    const uint32_t i = stack.back();
    stack.pop_back();
    const int x = static_cast<int>(i % a.width), y = static_cast<int>(i / a.width);
    const uint32_t next[4] = {i - 1, i + 1, i - a.width, i + a.width};
    const bool inside[4] = {x > 0, x + 1 < a.width, y > 0, y + 1 < a.height};
    for (int k = 0; k < 4; ++k) {
      const uint32_t j = next[k];
      if (!inside[k] || mask[j] || !a.keep[j]) continue;
      if ((point(i) - point(j)).norm() >= link_rtol * a.depth[i]) continue;
      if (!a.labels.empty() ? !movable(a.labels[j]) : (point(j) - seed.centroid).squaredNorm() > reach2) continue;
      mask[j] = 1;
      stack.push_back(j);
    }
  }
}

}  // namespace

MotionFallbackResult geometric_motion(int count, const std::function<AlignedFrame(int)>& frame,
                                      const std::vector<double>& times, const MotionFallbackOptions& o) {
  MotionFallbackResult result;
  result.moving_pixels.resize(count);
  std::map<int, AlignedFrame> cache;  // at most the current frame and `neighbour_frames` on each side
  auto get = [&](int k) -> const AlignedFrame& {
    auto it = cache.find(k);
    if (it == cache.end()) it = cache.emplace(k, frame(k)).first;
    return it->second;
  };
  std::vector<Region> regions;
  for (int k = 0; k < count; ++k) {
    while (!cache.empty() && cache.begin()->first < k - o.neighbour_frames) cache.erase(cache.begin());
    const AlignedFrame& cur = get(k);
    std::vector<const AlignedFrame*> neighbours;  // nearest first: most pixels are settled by the first
    for (int d = 1; d <= o.neighbour_frames; ++d) {
      if (k - d >= 0) neighbours.push_back(&get(k - d));
      if (k + d < count) neighbours.push_back(&get(k + d));
    }
    const auto mask = candidates(cur, neighbours, o.reprojection_rtol);
    FrameGeometry g{cur.width, cur.height, cur.world.data(), cur.depth.data(), cur.labels.empty() ? nullptr : cur.labels.data()};
    for (auto& c : cluster_pixels(g, mask, o.clusters)) {
      Region r;
      r.frame = k;
      double depth = 0;
      for (uint32_t i : c.pixels) depth += cur.depth[i];
      r.depth = static_cast<float>(depth / c.pixels.size());
      r.pixels = std::move(c.pixels);
      r.centroid = c.centroid;
      r.radius = c.radius;
      regions.push_back(std::move(r));
    }
  }
  result.regions = static_cast<int>(regions.size());

  // Tracks: greedy nearest-centroid matching frame to frame (constant velocity, gated by size).
  struct Track {
    std::vector<int> regions;
    Eigen::Vector3f velocity = Eigen::Vector3f::Zero();
  };
  std::vector<Track> tracks;
  std::vector<int> live;  // tracks that ended in the previous frame
  for (int k = 0, r0 = 0; k < count; ++k) {
    int r1 = r0;
    while (r1 < static_cast<int>(regions.size()) && regions[r1].frame == k) ++r1;
    struct Pair { float d; int track, region; };
    std::vector<Pair> pairs;
    for (int t : live) {
      const Region& last = regions[tracks[t].regions.back()];
      const float dt = static_cast<float>(times[k] - times[last.frame]);
      for (int r = r0; r < r1; ++r) {
        const float d = (last.centroid + tracks[t].velocity * dt - regions[r].centroid).norm();
        if (d < 2 * std::max(last.radius, regions[r].radius)) pairs.push_back({d, t, r});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
    std::vector<int> track_of(r1 - r0, -1);
    std::vector<int> next_live;
    for (const Pair& p : pairs) {
      if (track_of[p.region - r0] >= 0 || std::find(next_live.begin(), next_live.end(), p.track) != next_live.end()) continue;
      track_of[p.region - r0] = p.track;
      next_live.push_back(p.track);
    }
    for (int r = r0; r < r1; ++r) {
      int t = track_of[r - r0];
      if (t < 0) {
        t = static_cast<int>(tracks.size());
        tracks.emplace_back();
        next_live.push_back(t);
      } else {
        const Region& last = regions[tracks[t].regions.back()];
        const double dt = times[k] - times[last.frame];
        if (dt > 0) tracks[t].velocity = (regions[r].centroid - last.centroid) / static_cast<float>(dt);
      }
      tracks[t].regions.push_back(r);
    }
    live = std::move(next_live);
    r0 = r1;
  }

  // The pseudo-label rule, then each dynamic region grown to its whole object.
  std::vector<std::vector<int>> dynamic_regions(count);
  for (const Track& t : tracks) {
    int steps = 0, moving = 0;
    for (size_t k = 1; k < t.regions.size(); ++k) {
      const Region& a = regions[t.regions[k - 1]];
      const Region& b = regions[t.regions[k]];
      ++steps;
      moving += (b.centroid - a.centroid).norm() > o.move_rtol * 0.5f * (a.depth + b.depth);
    }
    const bool dynamic = steps > 0 && moving >= o.min_moving_steps && moving > o.majority * steps;
    (dynamic ? result.dynamic_tracks : result.static_tracks)++;
    if (dynamic)
      for (int r : t.regions) dynamic_regions[regions[r].frame].push_back(r);
  }
  for (int k = 0; k < count; ++k) {
    if (dynamic_regions[k].empty()) continue;
    const AlignedFrame a = frame(k);
    std::vector<uint8_t> mask(a.pixels(), 0);
    for (int r : dynamic_regions[k]) grow(a, regions[r], o.clusters.link_rtol, mask);
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) result.moving_pixels[k].push_back(static_cast<uint32_t>(i));
  }
  return result;
}

}  // namespace lfg::fusion
