#pragma once
// Local size and shape of a point set from its nearest neighbours (nanoflann KD-tree), the basis of
// the 3DGS initialisation rule: a splat is as large as the gaps to its neighbours.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace lfg::splat {

// Per point: sqrt of the mean squared distance to its k nearest other points (the point itself is
// excluded). Points with no neighbour (a set of one) get 0. threads = 0 uses every core.
std::vector<float> neighbour_rms_distances(const std::vector<Eigen::Vector3f>& points, int k, int threads = 0);

// Orientation and relative axis lengths of each point's neighbourhood (principal axes of the k
// nearest points and itself): rotation columns are the axes, largest first; relative_sigma has RMS 1
// (so multiplying by a neighbour distance keeps the splat's overall size).
struct LocalShape {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f relative_sigma = Eigen::Vector3f::Ones();
};
std::vector<LocalShape> neighbour_shapes(const std::vector<Eigen::Vector3f>& points, int k, int threads = 0);

}  // namespace lfg::splat
