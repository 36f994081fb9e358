#include "recon/metrics/cloud_metrics.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "recon/fusion/point_index.h"

namespace lfg::metrics {
namespace {

double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

bool surface_pixel(const PredictedFrame& f, size_t i) {
  if (f.confidence.empty() || !(f.confidence[i] > 0)) return false;
  if (f.has_motion() && f.motion[i] > 0.5f) return false;
  const float* p = &f.world_points[3 * i];
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && f.depth(i) > 0;
}

struct Surface {
  std::vector<Eigen::Vector3f> points;
  std::vector<double> depths;
};

// Every k-th surface pixel of the scored frames, k chosen so at most kMaxSurfacePoints remain.
Surface true_surface(const Prediction& truth, const std::vector<int>& frame_indices) {
  const std::set<int> wanted(frame_indices.begin(), frame_indices.end());
  std::set<int> taken;
  std::vector<const PredictedFrame*> frames;
  for (const PredictedFrame& f : truth.frames)
    if (wanted.count(f.frame_index) && taken.insert(f.frame_index).second && f.world_points.size() == 3 * truth.pixels())
      frames.push_back(&f);
  size_t count = 0;
  for (const PredictedFrame* f : frames)
    for (size_t i = 0; i < truth.pixels(); ++i) count += surface_pixel(*f, i);
  const size_t stride = std::max<size_t>(1, (count + kMaxSurfacePoints - 1) / kMaxSurfacePoints);
  Surface s;
  size_t seen = 0;
  for (const PredictedFrame* f : frames)
    for (size_t i = 0; i < truth.pixels(); ++i)
      if (surface_pixel(*f, i) && seen++ % stride == 0) {
        s.points.emplace_back(f->world_points[3 * i], f->world_points[3 * i + 1], f->world_points[3 * i + 2]);
        s.depths.push_back(f->depth(i));
      }
  return s;
}

// Median distance from (evenly subsampled) queries to their nearest neighbour in `index`.
double median_nearest(const std::vector<Eigen::Vector3f>& queries, const fusion::PointIndex& index) {
  const size_t stride = std::max<size_t>(1, (queries.size() + kMaxQueries - 1) / kMaxQueries);
  std::vector<double> d;
  d.reserve(queries.size() / stride + 1);
  for (size_t i = 0; i < queries.size(); i += stride) {
    uint32_t nearest = 0;
    float d2 = 0;
    if (index.nearest(queries[i], nearest, d2)) d.push_back(std::sqrt(static_cast<double>(d2)));
  }
  return median_of(d);
}

}  // namespace

CloudScores score_static_cloud(const PointCloud& fused, const Sim3& to_truth, const Prediction& truth,
                               const std::vector<int>& frame_indices) {
  CloudScores scores;
  Surface surface = true_surface(truth, frame_indices);
  std::vector<Eigen::Vector3f> moved;
  moved.reserve(fused.size());
  for (const Eigen::Vector3f& p : fused.position)
    if (p.allFinite()) moved.push_back(to_truth.apply(Eigen::Vector3d(p.cast<double>())).cast<float>());
  scores.fused_points = moved.size();
  scores.surface_points = surface.points.size();
  if (moved.empty() || surface.points.empty()) return scores;
  scores.median_depth = median_of(surface.depths);
  const fusion::PointIndex surface_index(std::move(surface.points));
  const fusion::PointIndex fused_index(std::move(moved));
  scores.accuracy_abs = median_nearest(fused_index.points(), surface_index);
  scores.completeness_abs = median_nearest(surface_index.points(), fused_index);
  scores.accuracy = scores.accuracy_abs / scores.median_depth;
  scores.completeness = scores.completeness_abs / scores.median_depth;
  scores.valid = scores.median_depth > 0;
  return scores;
}

}  // namespace lfg::metrics
