#include "render/camera_path.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "recon/error.h"
#include "render/scene_scale.h"

namespace lfg::render {
namespace {

// Rigid poses blended: centres linearly, rotations by slerp.
Eigen::Matrix4f blend(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b, float w) {
  const Eigen::Quaternionf qa(Eigen::Matrix3f(a.topLeftCorner<3, 3>())), qb(Eigen::Matrix3f(b.topLeftCorner<3, 3>()));
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = qa.slerp(w, qb).toRotationMatrix();
  out.topRightCorner<3, 1>() = (1 - w) * a.topRightCorner<3, 1>() + w * b.topRightCorner<3, 1>();
  return out;
}

// Poses by time (increasing), blended at T, held outside.
template <class TimeOf, class PoseOf, class Item>
Eigen::Matrix4f pose_at(const std::vector<Item>& items, double t, TimeOf time_of, PoseOf pose_of) {
  if (items.empty()) return Eigen::Matrix4f::Identity();
  if (t <= time_of(items.front())) return pose_of(items.front());
  if (t >= time_of(items.back())) return pose_of(items.back());
  const auto after = std::upper_bound(items.begin(), items.end(), t, [&](double v, const Item& i) { return v < time_of(i); });
  const Item& b = *after;
  const Item& a = *(after - 1);
  const double span = time_of(b) - time_of(a);
  return blend(pose_of(a), pose_of(b), span > 0 ? static_cast<float>((t - time_of(a)) / span) : 0.0f);
}

std::vector<const SceneCamera*> observed_cameras(const Scene4D& scene) {
  std::vector<const SceneCamera*> out;
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future) out.push_back(&c);
  std::stable_sort(out.begin(), out.end(), [](const SceneCamera* a, const SceneCamera* b) { return a->time < b->time; });
  return out;
}

// Comma-separated numbers; where DISTANCE[i], one in scene units or "Kx" (K times the scene's size).
std::vector<float> parse_numbers(const std::string& text, const std::string& spec, float size,
                                 const std::vector<bool>& distance) {
  std::vector<float> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (out.size() == distance.size())
      throw Error("--path " + spec + ": at most " + std::to_string(distance.size()) + " numbers");
    const bool relative = distance[out.size()] && !item.empty() && item.back() == 'x';
    std::istringstream number(relative ? item.substr(0, item.size() - 1) : item);
    float v = 0;
    if (!(number >> v) || !(number >> std::ws).eof() || !std::isfinite(v))
      throw Error("--path " + spec + ": '" + item + "' is not a number (scene units) or Kx (K times the scene's size)");
    out.push_back(relative ? v * size : v);
  }
  return out;
}

Eigen::Matrix4f read_pose(const nlohmann::json& key) {
  if (key.contains("cam_to_world")) {
    const auto& m = key.at("cam_to_world");
    if (m.size() != 4) throw Error("cam_to_world must be 4 rows of 4");
    Eigen::Matrix4f pose;
    for (int r = 0; r < 4; ++r) {
      if (m[r].size() != 4) throw Error("cam_to_world must be 4 rows of 4");
      for (int c = 0; c < 4; ++c) pose(r, c) = m[r][c].get<float>();
    }
    return pose;
  }
  const auto vec = [&](const char* name) {
    const auto& v = key.at(name);
    if (v.size() != 3) throw Error(std::string(name) + " must be [x, y, z]");
    return Eigen::Vector3f(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
  };
  const Eigen::Vector3f eye = vec("eye"), target = vec("target");
  if ((target - eye).norm() <= 0) throw Error("eye and target must differ");
  return look_at(eye, target);
}

CameraPath read_keyframes(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw file_error(file, "cannot open the path file (expected follow, orbit or FILE.json)");
  CameraPath path;
  path.kind = CameraPath::Kind::Keyframes;
  try {
    nlohmann::json j;
    in >> j;
    path.fov_y_deg = j.value("fov_y_deg", path.fov_y_deg);
    for (const auto& key : j.at("keyframes")) path.keyframes.push_back({key.at("time").get<double>(), read_pose(key)});
  } catch (const nlohmann::json::exception&) {
    throw file_error(file, "not a camera path: expected {\"keyframes\": [{\"time\": s, \"eye\": [x,y,z], \"target\": [x,y,z]} "
                           "or {\"time\": s, \"cam_to_world\": 4x4}, ...]}");
  } catch (const Error& e) {
    throw file_error(file, e.what());
  }
  if (path.keyframes.empty()) throw file_error(file, "the path has no keyframes");
  if (!(path.fov_y_deg > 1 && path.fov_y_deg < 179)) throw file_error(file, "fov_y_deg must be within (1, 179)");
  std::stable_sort(path.keyframes.begin(), path.keyframes.end(),
                   [](const CameraKeyframe& a, const CameraKeyframe& b) { return a.time < b.time; });
  return path;
}

}  // namespace

Eigen::Matrix4f ego_pose_at(const Scene4D& scene, double t) {
  return pose_at(observed_cameras(scene), t, [](const SceneCamera* c) { return c->time; },
                 [](const SceneCamera* c) { return c->cam_to_world; });
}

std::pair<double, double> timeline_span(const Scene4D& scene) {
  const std::vector<const SceneCamera*> cameras = observed_cameras(scene);
  if (cameras.empty()) return {0, 0};
  return {cameras.front()->time, cameras.back()->time};
}

CameraPath parse_camera_path(const std::string& spec, const Scene4D& scene) {
  const bool follow = spec.rfind("follow", 0) == 0, orbit = spec.rfind("orbit", 0) == 0;
  if (!follow && !orbit) return read_keyframes(spec);
  const std::string rest = spec.substr(follow ? 6 : 5);
  if (!rest.empty() && rest[0] != ':') throw Error("--path " + spec + ": expected follow[:BEHIND,ABOVE,AHEAD], orbit[:EL,DIST,TURNS] or FILE.json");
  const float size = measure_scene(scene).extent;
  // follow: three distances; orbit: degrees, a distance and a count.
  const std::vector<bool> distances = follow ? std::vector<bool>{true, true, true} : std::vector<bool>{false, true, false};
  const std::vector<float> v = rest.empty() ? std::vector<float>{} : parse_numbers(rest.substr(1), spec, size, distances);
  CameraPath path;
  if (follow) {
    path.kind = CameraPath::Kind::Follow;
    path.behind = v.size() > 0 ? v[0] : 0.15f * size;  // the viewer's chase camera (ui/camera_controller.cpp)
    path.above = v.size() > 1 ? v[1] : 0.05f * size;
    path.ahead = v.size() > 2 ? v[2] : 0.1f * size;
  } else {
    path.kind = CameraPath::Kind::Orbit;
    path.elevation_deg = v.size() > 0 ? v[0] : 25;
    path.distance = v.size() > 1 ? v[1] : 1.5f * size;
    path.turns = v.size() > 2 ? v[2] : 1;
    if (!(path.distance > 0)) throw Error("--path " + spec + ": DIST must be above 0");
  }
  return path;
}

Camera path_camera(const CameraPath& path, const Scene4D& scene, double t, double u, int width, int height) {
  Camera camera;
  switch (path.kind) {
    case CameraPath::Kind::Follow:
      camera.cam_to_world = follow_ego(ego_pose_at(scene, t), path.behind, path.above, path.ahead);
      break;
    case CameraPath::Kind::Orbit: {
      OrbitView view;
      view.target = ego_pose_at(scene, t).topRightCorner<3, 1>();
      view.azimuth_deg = static_cast<float>(360.0 * path.turns * u);
      view.elevation_deg = path.elevation_deg;
      view.distance = path.distance;
      view.fov_y_deg = path.fov_y_deg;
      return orbit_camera(view, width, height);
    }
    case CameraPath::Kind::Keyframes:
      camera.cam_to_world = pose_at(path.keyframes, t, [](const CameraKeyframe& k) { return k.time; },
                                    [](const CameraKeyframe& k) { return k.cam_to_world; });
      break;
  }
  camera.intrinsics = intrinsics_from_fov(path.fov_y_deg, width, height);
  camera.width = width;
  camera.height = height;
  return camera;
}

}  // namespace lfg::render
