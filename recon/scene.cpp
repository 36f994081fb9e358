#include "recon/scene.h"

namespace lfg {

void PointCloud::clear() { *this = PointCloud{}; }

void PointCloud::reserve(size_t n) {
  position.reserve(n);
  color.reserve(n);
  label.reserve(n);
  confidence.reserve(n);
  observations.reserve(n);
  frame_count.reserve(n);
}

void PointCloud::push_back(const Eigen::Vector3f& p, const std::array<uint8_t, 3>& rgb, uint8_t cls, float conf,
                           uint16_t seen, uint16_t frames) {
  position.push_back(p);
  color.push_back(rgb);
  label.push_back(cls);
  confidence.push_back(conf);
  observations.push_back(seen);
  frame_count.push_back(frames);
}

}  // namespace lfg
