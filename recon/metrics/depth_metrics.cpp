#include "recon/metrics/depth_metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace lfg::metrics {

const char* depth_alignment_name(DepthAlignment a) {
  switch (a) {
    case DepthAlignment::None: return "none";
    case DepthAlignment::MedianScale: return "median_scale";
    case DepthAlignment::ScaleShift: return "scale_shift";
  }
  return "?";
}

namespace {
double median(std::vector<float> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}
}  // namespace

DepthFit fit_depth_alignment(DepthAlignment a, const std::vector<float>& pred, const std::vector<float>& gt) {
  DepthFit fit;
  if (a == DepthAlignment::None) return fit;
  if (pred.size() < 2) {
    fit.valid = false;
    return fit;
  }
  if (a == DepthAlignment::MedianScale) {
    const double mp = median(pred);
    fit.valid = mp > 0;
    fit.scale = fit.valid ? median(gt) / mp : 1.0;
    return fit;
  }
  // Least squares: [sum d^2, sum d; sum d, n] [s; t] = [sum d d*; sum d*].
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < pred.size(); ++i) {
    const double d = pred[i], g = gt[i];
    normal(0, 0) += d * d;
    normal(0, 1) += d;
    rhs(0) += d * g;
    rhs(1) += g;
  }
  normal(1, 0) = normal(0, 1);
  normal(1, 1) = static_cast<double>(pred.size());
  if (std::abs(normal.determinant()) < 1e-12 * normal(0, 0) * normal(1, 1)) {
    fit.valid = false;  // all predicted depths equal: the shift and scale are not determined
    return fit;
  }
  const Eigen::Vector2d st = normal.ldlt().solve(rhs);
  fit.scale = st(0);
  fit.shift = st(1);
  return fit;
}

void DepthAccumulator::add(float pred, float gt, const DepthFit& fit) {
  const double d = std::max(kMinDepth, fit.scale * pred + fit.shift), g = gt;
  abs_rel_ += std::abs(d - g) / g;
  squared_ += (d - g) * (d - g);
  within_ += std::max(d / g, g / d) < 1.25 ? 1 : 0;
  ++count_;
}

DepthScores DepthAccumulator::scores() const {
  DepthScores s;
  s.pixels = count_;
  if (count_ == 0) return s;
  s.valid = true;
  s.abs_rel = abs_rel_ / count_;
  s.rmse = std::sqrt(squared_ / count_);
  s.delta1 = static_cast<double>(within_) / count_;
  return s;
}

}  // namespace lfg::metrics
