#include "splat/camera_poses.h"

#include <Eigen/SVD>
#include <algorithm>
#include <map>

namespace lfg::splat {

std::vector<const SceneCamera*> cameras_per_frame(const Scene4D& scene, bool future) {
  std::map<int, const SceneCamera*> by_frame;
  for (const SceneCamera& camera : scene.cameras) {
    if (camera.is_future != future) continue;
    auto [it, inserted] = by_frame.emplace(camera.frame_index, &camera);
    if (!inserted && future && camera.predicted_from > it->second->predicted_from) it->second = &camera;
  }
  std::vector<const SceneCamera*> out;
  for (const auto& [frame, camera] : by_frame) out.push_back(camera);
  std::stable_sort(out.begin(), out.end(), [](const SceneCamera* a, const SceneCamera* b) { return a->time < b->time; });
  return out;
}

Eigen::Quaterniond pose_rotation(const Eigen::Matrix4f& cam_to_world) {
  const Eigen::Matrix3d m = cam_to_world.topLeftCorner<3, 3>().cast<double>();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {  // a reflection: flip the axis of the smallest singular value
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    r = u * svd.matrixV().transpose();
  }
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace lfg::splat
