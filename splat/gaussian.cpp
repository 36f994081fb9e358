#include "splat/gaussian.h"

#include <algorithm>

namespace lfg::splat {

bool DynamicObject::visible_at(double t) const {
  return !times.empty() && t >= times.front() - 1e-9 && t <= times.back() + 1e-9;
}

Eigen::Matrix4f DynamicObject::pose_at(double t) const {
  if (times.empty()) return Eigen::Matrix4f::Identity();
  if (t <= times.front()) return object_to_world.front();
  if (t >= times.back()) return object_to_world.back();
  const size_t hi = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const size_t lo = hi - 1;
  const float f = static_cast<float>((t - times[lo]) / (times[hi] - times[lo]));
  const Eigen::Quaternionf qa(Eigen::Matrix3f(object_to_world[lo].topLeftCorner<3, 3>()));
  const Eigen::Quaternionf qb(Eigen::Matrix3f(object_to_world[hi].topLeftCorner<3, 3>()));
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = qa.slerp(f, qb).toRotationMatrix();
  out.topRightCorner<3, 1>() =
      (1 - f) * object_to_world[lo].topRightCorner<3, 1>() + f * object_to_world[hi].topRightCorner<3, 1>();
  return out;
}

size_t GaussianScene::dynamic_count() const {
  size_t n = 0;
  for (const auto& o : objects) n += o.gaussians.size();
  return n;
}

Gaussian transformed(const Gaussian& g, const Eigen::Matrix4f& rigid) {
  Gaussian out = g;
  const Eigen::Matrix3f r = rigid.topLeftCorner<3, 3>();
  out.position = r * g.position + rigid.topRightCorner<3, 1>();
  out.rotation = Eigen::Quaternionf(r) * g.rotation;
  out.rotation.normalize();
  return out;
}

namespace {
void append_objects_at(const std::vector<DynamicObject>& objects, double t, std::vector<Gaussian>& out) {
  for (const auto& o : objects) {
    if (!o.visible_at(t)) continue;
    const Eigen::Matrix4f pose = o.pose_at(t);
    for (const auto& g : o.gaussians) out.push_back(transformed(g, pose));
  }
}
}  // namespace

std::vector<Gaussian> GaussianScene::at_time(double t) const {
  std::vector<Gaussian> out;
  out.reserve(static_gaussians.size() + dynamic_count());
  out.insert(out.end(), static_gaussians.begin(), static_gaussians.end());
  append_objects_at(objects, t, out);
  return out;
}

std::vector<Gaussian> GaussianScene::dynamic_at_time(double t) const {
  std::vector<Gaussian> out;
  out.reserve(dynamic_count());
  append_objects_at(objects, t, out);
  return out;
}

}  // namespace lfg::splat
