#include "recon/synth/ray_cast.h"

#include <Eigen/Geometry>
#include <cmath>

#include "recon/synth/intersect.h"

namespace lfg::synth {
namespace {
Mat3 rotation_z(float a) { return Eigen::AngleAxisf(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 rotation_y(float a) { return Eigen::AngleAxisf(a, Vec3::UnitY()).toRotationMatrix(); }
}  // namespace

std::vector<PosedObject> pose_objects(const Street& street, double t) {
  std::vector<PosedObject> posed(street.objects.size());
  for (size_t i = 0; i < street.objects.size(); ++i) {
    const Object& o = street.objects[i];
    PosedObject& p = posed[i];
    p.object = &o;
    p.rotation = rotation_z(o.heading);
    p.position = o.start + static_cast<float>(o.speed * t) * Vec3(std::cos(o.heading), std::sin(o.heading), 0);
    p.parts = o.parts;
    for (Part& part : p.parts) {
      if (part.swing == 0) continue;
      const Mat3 r = rotation_y(part.swing * static_cast<float>(std::sin(o.gait * t + part.swing_phase)));
      part.center = part.pivot + r * (part.center - part.pivot);
      part.axes = r * part.axes;
    }
  }
  return posed;
}


void trace_ground(const Ray& r, float t_min, Nearest& best) {
  auto try_plane = [&](float z, bool road) {
    if (std::abs(r.direction.z()) < 1e-9f) return;
    const float t = (z - r.origin.z()) / r.direction.z();
    if (t <= t_min || t >= best.t) return;
    const Vec3 p = r.origin + t * r.direction;
    if ((std::abs(p.y()) < kRoadHalfWidth) != road) return;
    best.t = t;
    best.ground = true;
    best.object = -1;
    best.ground_material = road ? Material::Asphalt : Material::Sidewalk;
    best.normal = Vec3::UnitZ();
  };
  try_plane(0.0f, true);
  try_plane(kCurbHeight, false);
  for (float side : {-1.0f, 1.0f}) {
    if (std::abs(r.direction.y()) < 1e-9f) continue;
    const float t = (side * kRoadHalfWidth - r.origin.y()) / r.direction.y();
    if (t <= t_min || t >= best.t) continue;
    const Vec3 p = r.origin + t * r.direction;
    if (p.z() < 0 || p.z() > kCurbHeight) continue;
    best.t = t;
    best.ground = true;
    best.object = -1;
    best.ground_material = Material::Curb;
    best.normal = Vec3(0, -side, 0);
  }
}

void trace_object(const PosedObject& posed, int index, const Ray& r, float t_min, Nearest& best) {
  const Vec3 o = posed.rotation.transpose() * (r.origin - posed.position);
  const Vec3 d = posed.rotation.transpose() * r.direction;
  const Vec3 inv_d = d.cwiseInverse();
  if (enter_aabb(o, inv_d, posed.object->bounds_min, posed.object->bounds_max, t_min, best.t) < 0) return;
  for (size_t k = 0; k < posed.parts.size(); ++k) {
    const Part& part = posed.parts[k];
    const Vec3 op = part.axes.transpose() * (o - part.center), dp = part.axes.transpose() * d;
    ShapeHit hit;
    bool found = false;
    switch (part.shape) {
      case Shape::Box: found = intersect_box(op, dp, part.half, t_min, best.t, hit); break;
      case Shape::Cylinder: found = intersect_cylinder(op, dp, part.half, t_min, best.t, hit); break;
      case Shape::Ellipsoid: found = intersect_ellipsoid(op, dp, part.half, t_min, best.t, hit); break;
    }
    if (!found) continue;
    best.t = hit.t;
    best.object = index;
    best.part = static_cast<int>(k);
    best.ground = false;
    best.local = op + hit.t * dp;
    best.local_normal = hit.normal.normalized();
    best.normal = posed.rotation * (part.axes * best.local_normal);
  }
}

}  // namespace lfg::synth
