#include "recon/fusion/clusters.h"

#include <algorithm>
#include <array>
#include <numeric>

#include "recon/fusion/point_index.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

std::vector<Cluster> cluster_pixels(const FrameGeometry& f, const std::vector<uint8_t>& mask, const ClusterOptions& o) {
  const int w = f.width, h = f.height;
  const size_t n = static_cast<size_t>(w) * h;
  auto point = [&](size_t i) { return Eigen::Map<const Eigen::Vector3f>(f.world + 3 * i); };
  UnionFind uf(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!mask[i]) continue;
      const float gate = o.link_rtol * f.depth[i];
      if (x + 1 < w && mask[i + 1] && (point(i) - point(i + 1)).norm() < gate) uf.unite(i, i + 1);
      if (y + 1 < h && mask[i + w] && (point(i) - point(i + w)).norm() < gate) uf.unite(i, i + w);
    }
  std::vector<int32_t> region_of_root(n, -1);
  std::vector<std::vector<uint32_t>> regions;
  for (size_t i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    const uint32_t r = uf.find(static_cast<uint32_t>(i));
    if (region_of_root[r] < 0) {
      region_of_root[r] = static_cast<int32_t>(regions.size());
      regions.emplace_back();
    }
    regions[region_of_root[r]].push_back(static_cast<uint32_t>(i));
  }
  const size_t min_pixels = o.min_pixels > 0 ? static_cast<size_t>(o.min_pixels) : std::max<size_t>(8, n / 4000);
  regions.erase(std::remove_if(regions.begin(), regions.end(), [&](const auto& r) { return r.size() < min_pixels; }),
                regions.end());

  // 3D merge on an even subsample of each region.
  std::vector<Eigen::Vector3f> sample;
  std::vector<uint32_t> sample_region;
  std::vector<float> sample_gate;
  for (size_t r = 0; r < regions.size(); ++r) {
    const size_t step = std::max<size_t>(1, regions[r].size() / 200);
    for (size_t k = 0; k < regions[r].size(); k += step) {
      sample.push_back(point(regions[r][k]));
      sample_region.push_back(static_cast<uint32_t>(r));
      sample_gate.push_back(o.merge_rtol * f.depth[regions[r][k]]);
    }
  }
  UnionFind merge(regions.size());
  if (regions.size() > 1 && o.merge_rtol > 0) {
    const PointIndex index(sample);
    std::vector<uint32_t> hits;
    for (size_t s = 0; s < sample.size(); ++s) {
      index.within(sample[s], sample_gate[s], hits);
      for (uint32_t hit : hits) merge.unite(sample_region[s], sample_region[hit]);
    }
  }
  std::vector<Cluster> out;
  std::vector<int32_t> cluster_of(regions.size(), -1);
  for (size_t r = 0; r < regions.size(); ++r) {
    const uint32_t root = merge.find(static_cast<uint32_t>(r));
    if (cluster_of[root] < 0) {
      cluster_of[root] = static_cast<int32_t>(out.size());
      out.emplace_back();
    }
    auto& px = out[cluster_of[root]].pixels;
    px.insert(px.end(), regions[r].begin(), regions[r].end());
  }
  for (auto& c : out) describe_cluster(f, c);
  return out;
}

void describe_cluster(const FrameGeometry& f, Cluster& c) {
  auto point = [&](size_t i) { return Eigen::Map<const Eigen::Vector3f>(f.world + 3 * i); };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::array<uint32_t, kNumClasses> votes{};
  for (uint32_t i : c.pixels) {
    sum += point(i).cast<double>();
    if (f.labels && f.labels[i] < kNumClasses) ++votes[f.labels[i]];
  }
  c.centroid = (sum / static_cast<double>(c.pixels.size())).cast<float>();
  double r2 = 0;
  for (uint32_t i : c.pixels) r2 += (point(i) - c.centroid).squaredNorm();
  c.radius = static_cast<float>(std::sqrt(r2 / c.pixels.size()));
  if (f.labels) c.label = static_cast<uint8_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

}  // namespace lfg::fusion
