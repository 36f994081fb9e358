#include "render/camera_spec.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "recon/error.h"
#include "recon/scene_at_time.h"
#include "render/scene_scale.h"

namespace lfg::render {
namespace {

// The ego camera at T (the orbit's default target; before the first frame, the first camera), else
// the static cloud's centroid.
Eigen::Vector3f orbit_target(const Scene4D& scene, double time) {
  int i = visible_at(scene, time, FramePreference::Observed, 0).camera;
  if (i < 0 && !scene.cameras.empty()) i = 0;
  if (i >= 0) return scene.cameras[i].cam_to_world.topRightCorner<3, 1>();
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const auto& p : scene.static_cloud.position) sum += p;
  return scene.static_cloud.empty() ? sum : Eigen::Vector3f(sum / static_cast<float>(scene.static_cloud.size()));
}

// The observed camera of that frame, else its first predicted one.
int frame_camera(const Scene4D& scene, int frame_index) {
  int future = -1;
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    if (scene.cameras[i].frame_index != frame_index) continue;
    if (!scene.cameras[i].is_future) return static_cast<int>(i);
    if (future < 0) future = static_cast<int>(i);
  }
  return future;
}

}  // namespace

CameraChoice parse_camera_spec(const std::string& spec, const Scene4D& scene, double time, int width, int height) {
  CameraChoice out;
  out.time = time;
  if (spec.rfind("frame:", 0) == 0) {
    int k = 0;
    std::istringstream in(spec.substr(6));
    if (!(in >> k) || !in.eof()) throw Error("--camera " + spec + ": expected frame:K with an integer K");
    const int i = frame_camera(scene, k);
    if (i < 0) throw Error("--camera " + spec + ": the scene has no camera of frame " + std::to_string(k));
    const SceneCamera& c = scene.cameras[i];
    if (!c.intrinsics.valid() || c.width <= 0) throw Error("--camera " + spec + ": that camera has no intrinsics");
    out.camera = camera_through_frame(c.cam_to_world, c.intrinsics, c.width, c.height, width, height);
    out.time = c.time;
    out.frame_camera = i;
    return out;
  }
  if (spec.rfind("orbit:", 0) == 0) {
    OrbitView v;
    char comma1 = 0, comma2 = 0;
    // DIST in scene units, or "Kx": K times the scene's size (its robust radius, render/scene_scale.h),
    // which is right for a scene 3 units across and for one 300 units across alike.
    const bool relative = !spec.empty() && spec.back() == 'x';
    std::istringstream numbers(relative ? spec.substr(6, spec.size() - 7) : spec.substr(6));
    if (!(numbers >> v.azimuth_deg >> comma1 >> v.elevation_deg >> comma2 >> v.distance) || comma1 != ',' ||
        comma2 != ',' || !(numbers >> std::ws).eof() || !(v.distance > 0))
      throw Error("--camera " + spec + ": expected orbit:AZ,EL,DIST (degrees, degrees, scene units > 0, or Kx: K times the scene's size)");
    if (relative) v.distance *= measure_scene(scene).extent;
    v.target = orbit_target(scene, time);
    out.camera = orbit_camera(v, width, height);
    return out;
  }
  out.camera = read_camera_json(spec, scene, time, width, height);
  return out;
}

Camera read_camera_json(const std::filesystem::path& path, const Scene4D& scene, double time, int width, int height) {
  std::ifstream file(path);
  if (!file) throw file_error(path.string(), "cannot open the camera file (expected frame:K, orbit:AZ,EL,DIST or FILE.json)");
  nlohmann::json j;
  try {
    file >> j;
    if (j.contains("orbit")) {
      const auto& o = j["orbit"];
      OrbitView v;
      v.target = o.contains("target") ? Eigen::Vector3f(o["target"][0], o["target"][1], o["target"][2])
                                      : orbit_target(scene, time);
      v.azimuth_deg = o.value("azimuth_deg", 0.0f);
      v.elevation_deg = o.value("elevation_deg", 20.0f);
      v.distance = o.value("distance", 10.0f);
      v.fov_y_deg = o.value("fov_y_deg", 50.0f);
      return orbit_camera(v, width, height);
    }
    Eigen::Matrix4f pose;
    const auto& m = j.at("cam_to_world");
    if (m.size() != 4) throw Error("cam_to_world must be 4 rows of 4");
    for (int r = 0; r < 4; ++r) {
      if (m[r].size() != 4) throw Error("cam_to_world must be 4 rows of 4");
      for (int c = 0; c < 4; ++c) pose(r, c) = m[r][c].get<float>();
    }
    const Intrinsics k{j.at("fx").get<float>(), j.at("fy").get<float>(), j.at("cx").get<float>(), j.at("cy").get<float>()};
    const int w = j.at("width").get<int>(), h = j.at("height").get<int>();
    if (!k.valid() || w <= 0 || h <= 0) throw Error("fx, fy, width and height must be positive");
    return camera_through_frame(pose, k, w, h, width, height);
  } catch (const nlohmann::json::exception& e) {
    throw file_error(path.string(), std::string("not a camera file: ") + e.what());
  } catch (const Error& e) {
    throw file_error(path.string(), e.what());
  }
}

}  // namespace lfg::render
