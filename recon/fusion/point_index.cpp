#include "recon/fusion/point_index.h"

#include <nanoflann.hpp>

namespace lfg::fusion {
namespace {
struct Adaptor {
  const std::vector<Eigen::Vector3f>* pts;
  size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return (*pts)[i][d]; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using Kd = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, uint32_t>;
}  // namespace

struct PointIndex::Tree {
  Adaptor adaptor;
  Kd kd;
  explicit Tree(const std::vector<Eigen::Vector3f>* p) : adaptor{p}, kd(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    kd.buildIndex();
  }
};

PointIndex::PointIndex(std::vector<Eigen::Vector3f> points) : points_(std::move(points)) {
  if (!points_.empty()) tree_ = std::make_unique<Tree>(&points_);
}
PointIndex::~PointIndex() = default;

bool PointIndex::nearest(const Eigen::Vector3f& q, uint32_t& index, float& distance2) const {
  if (!tree_) return false;
  tree_->kd.knnSearch(q.data(), 1, &index, &distance2);
  return true;
}

void PointIndex::within(const Eigen::Vector3f& q, float radius, std::vector<uint32_t>& out) const {
  out.clear();
  if (!tree_) return;
  std::vector<std::pair<uint32_t, float>> hits;
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->kd.radiusSearch(q.data(), radius * radius, hits, params);
  for (const auto& h : hits) out.push_back(h.first);
}

}  // namespace lfg::fusion
