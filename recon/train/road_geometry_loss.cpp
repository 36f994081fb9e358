#include "recon/train/road_geometry_loss.h"

#include <torch/torch.h>

#include <cmath>

#include "recon/semantics.h"

namespace lfg::train {
namespace {

constexpr double kMinDepth = 1e-3;
constexpr int64_t kRoad = static_cast<int64_t>(SemanticClass::Road);
// Cars and people stand on the road: the classes that can move.
bool stands_on_road(int64_t c) { return c >= 0 && c < kNumClasses && can_move(static_cast<SemanticClass>(c)); }
constexpr double kMinRoadFraction = 0.02;  // less road than this fits no plane worth trusting
// A ray that meets the plane beyond this many times the road's median depth is at the horizon, where
// the intersection is too sensitive to the fit to teach anything.
constexpr double kMaxDepthOverMedian = 30.0;
// The fitted plane is turned to within 10 degrees of the camera's down axis: a dash camera looks along
// the road. A free fit let the student escape into a road that is a wall at one depth, which is a plane
// too, and a gate on the normal then left that wall without a target (lfg-street-8's first run: by step
// 600 the nearer road's fitted normal was along the view on kitti-seq1, and LiDAR AbsRel went 0.290 ->
// 0.507). Turned, a wall is pulled back to a road.
constexpr double kMaxTiltDegrees = 10.0;

// `normal` (unit) turned towards the camera's down axis (0, 1, 0) until the
// angle between them is at most kMaxTiltDegrees.
torch::Tensor limit_tilt(const torch::Tensor& normal) {
  const torch::Tensor down = torch::tensor({0.0, 1.0, 0.0}, normal.options());
  const double cos_max = std::cos(kMaxTiltDegrees * M_PI / 180.0);
  if (normal.dot(down).item<double>() >= cos_max) return normal;
  const torch::Tensor side = normal - normal.dot(down) * down;
  const double side_norm = side.norm().item<double>();
  if (side_norm < 1e-9) return down;  // a normal straight up: no side to lean to
  return down * cos_max + side / side_norm * std::sqrt(1 - cos_max * cos_max);
}

}  // namespace

torch::Tensor road_geometry_targets(const torch::Tensor& points_in, const torch::Tensor& classes_in) {
  const torch::Tensor points = points_in.detach().to(torch::kCPU, torch::kDouble).contiguous();
  const torch::Tensor classes = classes_in.to(torch::kCPU, torch::kLong).contiguous();
  const int64_t h = points.size(0), w = points.size(1);
  torch::Tensor target = torch::zeros({h, w}, torch::kFloat);
  const torch::Tensor z = points.select(-1, 2);
  const torch::Tensor road = (classes == kRoad) & (z > kMinDepth);
  if (road.sum().item<int64_t>() < kMinRoadFraction * h * w) return target;
  const double median = z.masked_select(road).median().item<double>();
  const torch::Tensor nearer = points.index({road & (z <= median)});  // [n,3]
  const torch::Tensor centre = nearer.mean(0);
  const torch::Tensor spread = (nearer - centre).t().matmul(nearer - centre) / nearer.size(0);
  torch::Tensor normal = std::get<1>(torch::linalg_eigh(spread)).select(1, 0);  // smallest eigenvalue's
  double distance = normal.dot(centre).item<double>();
  if (distance < 0) {
    normal = -normal;
    distance = -distance;
  }
  normal = limit_tilt(normal);
  distance = torch::matmul(nearer, normal).median().item<double>();
  if (!(distance > 0)) return target;
  // Where each pixel's ray meets the plane.
  const torch::Tensor rays = points / z.clamp_min(kMinDepth).unsqueeze(-1);
  const torch::Tensor along = torch::matmul(rays, normal);
  torch::Tensor plane_depth = torch::where(along > 1e-9, distance / along.clamp_min(1e-9), torch::zeros_like(along));
  plane_depth = torch::where(plane_depth < kMaxDepthOverMedian * median, plane_depth, torch::zeros_like(plane_depth));

  const auto cls = classes.accessor<int64_t, 2>();
  const auto plane = plane_depth.accessor<double, 2>();
  auto out = target.accessor<float, 2>();
  for (int64_t u = 0; u < w; ++u) {
    double contact = 0;  // the road depth under the current run of object pixels (0: none seen)
    for (int64_t v = h - 1; v >= 0; --v) {
      const int64_t c = cls[v][u];
      if (c == kRoad) {
        out[v][u] = static_cast<float>(plane[v][u]);
      } else if (stands_on_road(c)) {
        // A run's bottom pixel: it stands on the road only if the pixel below is road.
        if (v == h - 1 || !stands_on_road(cls[v + 1][u])) contact = v + 1 < h && cls[v + 1][u] == kRoad ? plane[v + 1][u] : 0;
        out[v][u] = static_cast<float>(contact);
      }
    }
  }
  return target;
}

torch::Tensor road_geometry_loss(const torch::Tensor& local_points, const torch::Tensor& classes,
                                 RoadWeighting weighting, torch::Tensor* has_target) {
  const int64_t b = local_points.size(0), f = local_points.size(1);
  std::vector<torch::Tensor> targets;
  for (int64_t i = 0; i < b; ++i)
    for (int64_t j = 0; j < f; ++j) targets.push_back(road_geometry_targets(local_points[i][j], classes[i][j]));
  const torch::Tensor target =
      torch::stack(targets).view({b, f, local_points.size(2), local_points.size(3)}).to(local_points.options());
  const torch::Tensor mask = (target > 0).to(local_points.scalar_type());
  const torch::Tensor z = local_points.select(-1, 2).clamp_min(kMinDepth);
  const torch::Tensor error = (torch::log(z) - torch::log(target.clamp_min(kMinDepth))).abs() * mask;
  const torch::Tensor count = mask.sum({2, 3});
  if (has_target) *has_target = (count > 0).to(local_points.scalar_type());
  if (weighting == RoadWeighting::kPerPixel) return error.sum({2, 3}) / count.clamp_min(1.0);
  const torch::Tensor row_count = mask.sum(3);  // [B,F,H]
  const torch::Tensor row_mean = error.sum(3) / row_count.clamp_min(1.0);
  return row_mean.sum(2) / (row_count > 0).to(local_points.scalar_type()).sum(2).clamp_min(1.0);
}

}  // namespace lfg::train
