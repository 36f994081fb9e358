#include "splat/nearest_neighbours.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <thread>

#include "recon/thread_count.h"

namespace lfg::splat {
namespace {

struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                   PointsAdaptor, 3, uint32_t>;

// Runs body(begin, end) over [0, n) split into contiguous ranges, one per thread.
template <class Body>
void parallel_ranges(size_t n, int threads, const Body& body) {
  size_t count = static_cast<size_t>(usable_threads(threads));
  count = std::max<size_t>(1, std::min(count, n / 4096));  // small sets are not worth a thread
  if (count == 1) return body(size_t{0}, n);
  std::vector<std::thread> workers;
  for (size_t t = 0; t < count; ++t)
    workers.emplace_back([&, t] { body(n * t / count, n * (t + 1) / count); });
  for (auto& w : workers) w.join();
}

// Calls visit(i, neighbour indices, squared distances, found) for every point, self excluded.
template <class Visit>
void for_each_neighbourhood(const std::vector<Eigen::Vector3f>& points, int k, int threads, const Visit& visit) {
  if (points.empty() || k <= 0) return;
  const PointsAdaptor adaptor{points};
  const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const size_t want = std::min(static_cast<size_t>(k) + 1, points.size());
  parallel_ranges(points.size(), threads, [&](size_t begin, size_t end) {
    std::vector<uint32_t> index(want), neighbour(want);
    std::vector<float> dist2(want), neighbour_dist2(want);
    for (size_t q = begin; q < end; ++q) {
      const size_t i = tree.vAcc[q];  // leaf order: neighbouring queries touch the same memory
      const size_t found = tree.knnSearch(points[i].data(), want, index.data(), dist2.data());
      // The query point is its own nearest neighbour; drop it. When more than k duplicates of it
      // crowd it out of the result, every entry is at distance 0 and dropping the last is the same.
      size_t kept = 0;
      bool self_dropped = false;
      for (size_t j = 0; j < found; ++j) {
        if (!self_dropped && index[j] == i) {
          self_dropped = true;
          continue;
        }
        neighbour[kept] = index[j];
        neighbour_dist2[kept] = dist2[j];
        ++kept;
      }
      if (!self_dropped) kept = found - 1;
      visit(i, neighbour.data(), neighbour_dist2.data(), kept);
    }
  });
}

}  // namespace

std::vector<float> neighbour_rms_distances(const std::vector<Eigen::Vector3f>& points, int k, int threads) {
  std::vector<float> out(points.size(), 0.0f);
  for_each_neighbourhood(points, k, threads, [&](size_t i, const uint32_t*, const float* dist2, size_t found) {
    if (found == 0) return;
    double sum = 0;
    for (size_t j = 0; j < found; ++j) sum += dist2[j];
    out[i] = static_cast<float>(std::sqrt(sum / static_cast<double>(found)));
  });
  return out;
}

std::vector<LocalShape> neighbour_shapes(const std::vector<Eigen::Vector3f>& points, int k, int threads) {
  std::vector<LocalShape> out(points.size());
  for_each_neighbourhood(points, k, threads, [&](size_t i, const uint32_t* index, const float*, size_t found) {
    if (found < 2) return;  // fewer than three points span no plane: keep a sphere
    Eigen::Vector3d mean = points[i].cast<double>();
    for (size_t j = 0; j < found; ++j) mean += points[index[j]].cast<double>();
    mean /= static_cast<double>(found + 1);
    Eigen::Vector3d d = points[i].cast<double>() - mean;
    Eigen::Matrix3d cov = d * d.transpose();
    for (size_t j = 0; j < found; ++j) {
      d = points[index[j]].cast<double>() - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
    const double total = lambda.sum();
    if (!(total > 0)) return;
    Eigen::Matrix3d axes;
    axes << eig.eigenvectors().col(2), eig.eigenvectors().col(1), eig.eigenvectors().col(0);
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a proper rotation, not a reflection
    out[i].rotation = Eigen::Quaternionf(axes.cast<float>()).normalized();
    out[i].relative_sigma = Eigen::Vector3d(std::sqrt(3 * lambda[2] / total), std::sqrt(3 * lambda[1] / total),
                                            std::sqrt(3 * lambda[0] / total))
                                .cast<float>();
  });
  return out;
}

}  // namespace lfg::splat
