#include "recon/fusion/road_contact_depth.h"

#include <algorithm>
#include <map>

#include "recon/semantics.h"

namespace lfg::fusion {

float plane_depth(const RoadPlane& plane, const Intrinsics& k, float u, float v) {
  const Eigen::Vector3f ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f);
  const float along = plane.normal.dot(ray);
  return along < 0 ? -plane.height / along : 0.0f;
}

int road_contact_depth(const std::vector<uint32_t>& pixels, int width, int height, const uint8_t* labels,
                       const RoadPlane& plane, const Intrinsics& k, std::vector<float>& depth) {
  if (!plane.valid() || !labels || pixels.empty()) return 0;
  constexpr uint8_t kRoad = static_cast<uint8_t>(SemanticClass::Road);
  std::map<int, int> lowest;  // column -> lowest row of the region
  for (uint32_t i : pixels) {
    const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
    auto [it, fresh] = lowest.emplace(x, y);
    if (!fresh) it->second = std::max(it->second, y);
  }
  // A segmenter's outline is a pixel or two off: the road may begin up to 2 rows below.
  std::map<int, float> contact;  // column -> depth of its foot
  for (const auto& [x, y] : lowest)
    for (int below = y + 1; below <= std::min(y + 2, height - 1); ++below)
      if (labels[static_cast<size_t>(below) * width + x] == kRoad) {
        const float z = plane_depth(plane, k, static_cast<float>(x), static_cast<float>(y) + 0.5f);
        if (z > 0) contact[x] = z;
        break;
      }
  if (contact.empty()) return 0;
  depth.resize(pixels.size());
  for (size_t p = 0; p < pixels.size(); ++p) {
    const int x = static_cast<int>(pixels[p] % width);
    auto next = contact.lower_bound(x);  // the nearest contact column, either side
    if (next == contact.end() || (next != contact.begin() && x - std::prev(next)->first < next->first - x)) --next;
    depth[p] = next->second;
  }
  return static_cast<int>(contact.size());
}

}  // namespace lfg::fusion
