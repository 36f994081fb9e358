#include "ui/selection.h"

#include <Eigen/Geometry>

namespace lfg::ui {

bool project_to_pixel(const Eigen::Matrix4f& view_proj, const Viewport& viewport, const Eigen::Vector3f& p,
                      Eigen::Vector2f* pixel, float* ndc_depth) {
  const Eigen::Vector4f clip = view_proj * p.homogeneous();
  if (clip.w() <= 1e-6f) return false;
  const Eigen::Vector3f ndc = clip.head<3>() / clip.w();
  // NDC y points up; pixel rows count down from the top.
  *pixel = {(ndc.x() * 0.5f + 0.5f) * viewport.width, (0.5f - ndc.y() * 0.5f) * viewport.height};
  if (ndc_depth) *ndc_depth = ndc.z();
  return true;
}

int pick_nearest(const std::vector<Eigen::Vector3f>& centres, const Eigen::Matrix4f& view_proj,
                 const Viewport& viewport, const Eigen::Vector2f& mouse, float radius) {
  int best = -1;
  float best_distance = 0, best_depth = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    Eigen::Vector2f pixel;
    float depth = 0;
    if (!project_to_pixel(view_proj, viewport, centres[i], &pixel, &depth) || depth < -1 || depth > 1) continue;
    const float d = (pixel - mouse).norm();
    if (d > radius) continue;
    // Screen distance decides; within half a pixel the one nearer the viewer wins.
    const bool better = best < 0 || d < best_distance - 0.5f || (d <= best_distance + 0.5f && depth < best_depth);
    if (better) {
      best = static_cast<int>(i);
      best_distance = d;
      best_depth = depth;
    }
  }
  return best;
}

}  // namespace lfg::ui
