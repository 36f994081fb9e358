#include "render/layers.h"

namespace lfg::render {

void LineLayer::add_segment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Rgba8& color) {
  positions.push_back(a);
  positions.push_back(b);
  colors.push_back(color);
  colors.push_back(color);
}

void LineLayer::add_polyline(const std::vector<Eigen::Vector3f>& points, const Rgba8& color) {
  for (size_t i = 1; i < points.size(); ++i) add_segment(points[i - 1], points[i], color);
}

}  // namespace lfg::render
