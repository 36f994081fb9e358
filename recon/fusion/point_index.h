#pragma once
// A KD-tree over a 3D point set (nanoflann) with the two queries fusion needs, kept in one place so
// the rest of the code does not depend on nanoflann's version-specific API.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace lfg::fusion {

class PointIndex {
 public:
  explicit PointIndex(std::vector<Eigen::Vector3f> points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  // Index of the nearest point and its squared distance; returns false on an empty set.
  bool nearest(const Eigen::Vector3f& q, uint32_t& index, float& distance2) const;
  // Indices of the points within `radius` of q (unsorted).
  void within(const Eigen::Vector3f& q, float radius, std::vector<uint32_t>& out) const;

 private:
  struct Tree;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace lfg::fusion
