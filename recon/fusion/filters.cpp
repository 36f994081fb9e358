#include "recon/fusion/filters.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "recon/semantics.h"

namespace lfg::fusion {

FilterCounts& FilterCounts::operator+=(const FilterCounts& o) {
  total += o.total;
  non_finite += o.non_finite;
  behind_camera += o.behind_camera;
  low_confidence += o.low_confidence;
  sky += o.sky;
  depth_edge += o.depth_edge;
  normal_edge += o.normal_edge;
  kept += o.kept;
  return *this;
}

std::string FilterCounts::summary() const {
  return "kept " + std::to_string(kept) + " of " + std::to_string(total) + " pixels (non-finite " +
         std::to_string(non_finite) + ", behind camera " + std::to_string(behind_camera) + ", low confidence " +
         std::to_string(low_confidence) + ", sky " + std::to_string(sky) + ", depth edge " +
         std::to_string(depth_edge) + ", normal edge " + std::to_string(normal_edge) + ")";
}

namespace {

enum Reason : uint8_t { kKeep = 1, kNonFinite = 2, kBehind, kLowConf, kSky, kDepthEdge, kNormalEdge };

float confidence_threshold(const PredictedFrame& f, const FilterOptions& o) {
  float thr = o.min_confidence;
  if (o.confidence_percentile > 0 && !f.confidence.empty()) {
    std::vector<float> c;
    c.reserve(f.confidence.size());
    for (float v : f.confidence)
      if (std::isfinite(v)) c.push_back(v);
    if (!c.empty()) {
      const double q = std::clamp(o.confidence_percentile, 0.0f, 100.0f) / 100.0;
      auto it = c.begin() + static_cast<long>(std::min(c.size() - 1, static_cast<size_t>(q * c.size())));
      std::nth_element(c.begin(), it, c.end());
      thr = std::max(thr, *it);
    }
  }
  return thr;
}

// Second difference of depth along one axis is large: one side of a discontinuity.
inline bool depth_jump(float dm, float d, float dp, float rtol) { return std::abs(dm + dp - 2 * d) > rtol * d; }

}  // namespace

void filter_frame(const PredictedFrame& f, int width, int height, const FilterOptions& o, std::vector<uint8_t>& keep,
                  FilterCounts& counts) {
  const size_t n = static_cast<size_t>(width) * height;
  keep.assign(n, 0);
  const float* local = f.local_points.data();
  const float* world = f.world_points.data();
  const bool has_conf = f.confidence.size() == n;
  const bool sky_test = o.remove_sky && f.semantics.size() == n * kNumClasses;
  const float thr = confidence_threshold(f, o);
  const uint8_t sky = static_cast<uint8_t>(SemanticClass::Sky);

  // Pass 1: per-pixel rules. keep holds the reason code.
  for (size_t i = 0; i < n; ++i) {
    const float* l = local + 3 * i;
    const float* w = world + 3 * i;
    const float c = has_conf ? f.confidence[i] : 1.0f;
    uint8_t r = kKeep;
    if (!(std::isfinite(l[0]) && std::isfinite(l[1]) && std::isfinite(l[2]) && std::isfinite(w[0]) &&
          std::isfinite(w[1]) && std::isfinite(w[2]) && std::isfinite(c)))
      r = kNonFinite;
    else if (!(l[2] > 0))
      r = kBehind;
    else if (c < thr)
      r = kLowConf;
    else if (sky_test && f.label(i) == sky)
      r = kSky;
    keep[i] = r;
  }

  // Pass 2: edges, judged on pixels that passed pass 1 (neighbours that did not are ignored).
  if (o.depth_edge_rtol > 0) {
    const float rtol = o.depth_edge_rtol;
    auto depth_at = [&](size_t i) { return local[3 * i + 2]; };
    auto usable = [&](size_t i) { return keep[i] == kKeep || keep[i] == kDepthEdge; };
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (keep[i] != kKeep) continue;
        const float d = depth_at(i);
        bool edge = false;
        if (x > 0 && x + 1 < width && usable(i - 1) && usable(i + 1))
          edge = depth_jump(depth_at(i - 1), d, depth_at(i + 1), rtol);
        if (!edge && y > 0 && y + 1 < height && usable(i - width) && usable(i + width))
          edge = depth_jump(depth_at(i - width), d, depth_at(i + width), rtol);
        if (edge) keep[i] = kDepthEdge;
      }
  }
  if (o.normal_edge_degrees > 0) {
    std::vector<Eigen::Vector3f> normal(n, Eigen::Vector3f::Zero());
    auto p = [&](size_t i) { return Eigen::Map<const Eigen::Vector3f>(local + 3 * i); };
    for (int y = 1; y + 1 < height; ++y)
      for (int x = 1; x + 1 < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (keep[i] != kKeep) continue;
        const Eigen::Vector3f nrm = (p(i + 1) - p(i - 1)).cross(p(i + width) - p(i - width));
        const float len = nrm.norm();
        if (len > 0 && std::isfinite(len)) normal[i] = nrm / len;
      }
    const float cos_max = std::cos(o.normal_edge_degrees * static_cast<float>(M_PI) / 180.0f);
    for (int y = 1; y + 1 < height; ++y)
      for (int x = 1; x + 1 < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (keep[i] != kKeep || normal[i].isZero()) continue;
        for (size_t j : {i - 1, i + 1, i - width, i + width})
          if (!normal[j].isZero() && normal[i].dot(normal[j]) < cos_max) {
            keep[i] = kNormalEdge;
            break;
          }
      }
  }

  FilterCounts c;
  c.total = n;
  for (size_t i = 0; i < n; ++i) {
    switch (keep[i]) {
      case kKeep: ++c.kept; break;
      case kNonFinite: ++c.non_finite; break;
      case kBehind: ++c.behind_camera; break;
      case kLowConf: ++c.low_confidence; break;
      case kSky: ++c.sky; break;
      case kDepthEdge: ++c.depth_edge; break;
      case kNormalEdge: ++c.normal_edge; break;
    }
    keep[i] = keep[i] == kKeep;
  }
  counts += c;
}

}  // namespace lfg::fusion
