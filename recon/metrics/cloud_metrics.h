#pragma once
// Accuracy and completeness of a fused static cloud against the true surface, in units of the true
// scene's median depth (so figures compare across scales):
//   accuracy     = median over fused points of the distance to the nearest true surface point;
//   completeness = median over true surface points of the distance to the nearest fused point.
// The true surface is the ground truth's world points on pixels with conf > 0 (not sky) that do not
// move (motion <= 0.5 where the truth has motion maps), of the frames scored; it is subsampled evenly
// to at most kMaxSurfacePoints, and each direction's queries to at most kMaxQueries points.
#include <cstddef>
#include <vector>

#include "recon/metrics/trajectory_metrics.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::metrics {

inline constexpr size_t kMaxSurfacePoints = 1000000;
inline constexpr size_t kMaxQueries = 200000;

struct CloudScores {
  bool valid = false;
  double accuracy = 0, completeness = 0;          // / median_depth
  double accuracy_abs = 0, completeness_abs = 0;  // ground-truth units
  double median_depth = 0;                        // of the surface pixels, ground-truth units
  size_t fused_points = 0, surface_points = 0;    // in the two point sets (after subsampling)
};

// `fused` is in the scene's world frame, `to_truth` maps it into the ground truth's. Invalid scores
// when either point set is empty.
CloudScores score_static_cloud(const PointCloud& fused, const Sim3& to_truth, const Prediction& truth,
                               const std::vector<int>& frame_indices);

}  // namespace lfg::metrics
