#pragma once
// Depth metrics (AbsRel, RMSE, delta < 1.25) after aligning predicted depth to ground truth, as
// defined in the evaluation notes: median scale s = median(d*) / median(d), or least-squares scale
// and shift from the 2x2 normal equations. After a shift, depth is clamped to kMinDepth.
#include <cstdint>
#include <vector>

namespace lfg::metrics {

enum class DepthAlignment { None, MedianScale, ScaleShift };
const char* depth_alignment_name(DepthAlignment a);  // "none", "median_scale", "scale_shift"

inline constexpr double kMinDepth = 1e-3;

struct DepthFit {
  double scale = 1, shift = 0;
  bool valid = true;  // false when too few pixels (the metrics of such a fit are skipped)
};

// Fits an alignment over paired valid samples (pred > 0 and gt > 0, both finite).
DepthFit fit_depth_alignment(DepthAlignment a, const std::vector<float>& pred, const std::vector<float>& gt);

struct DepthScores {
  bool valid = false;
  double abs_rel = 0, rmse = 0, delta1 = 0;
  int64_t pixels = 0;
};

// Pools errors over pixels; add() applies a fit to each predicted depth.
class DepthAccumulator {
 public:
  void add(float pred, float gt, const DepthFit& fit);
  DepthScores scores() const;

 private:
  double abs_rel_ = 0, squared_ = 0;
  int64_t within_ = 0, count_ = 0;
};

}  // namespace lfg::metrics
