#include "recon/fusion/scene_io.h"

#include <cstring>
#include <nlohmann/json.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/instance_track.h"
#include "recon/file_read.h"
#include "recon/json_integer.h"
#include "recon/npz.h"

namespace lfg::fusion {
namespace {

using nlohmann::json;

// The arrays file scene.json names: a file inside the scene folder, never a path out of it (a
// shared scene must not make the reader open ../../anything or /dev/zero).
std::filesystem::path scene_arrays_path(const std::filesystem::path& dir, const json& j, const std::string& jfile) {
  if (!j.contains("arrays")) return dir / "scene.npz";
  if (!j["arrays"].is_string()) throw file_error(jfile, "'arrays' is not a file name");
  const std::filesystem::path name = j["arrays"].get<std::string>();
  bool plain = !name.empty() && name.is_relative();
  for (const auto& part : name) plain = plain && part != ".." && part != ".";
  if (!plain)
    throw file_error(jfile, "'arrays' names '" + printable_excerpt(name.string()) +
                                "'; it must be a file inside the scene folder");
  std::error_code ec;
  const auto folder = std::filesystem::weakly_canonical(dir, ec);
  const auto target = std::filesystem::weakly_canonical(dir / name, ec);
  const auto rel = target.lexically_relative(folder);
  if (ec || rel.empty() || *rel.begin() == "..")
    throw file_error(jfile, "'arrays' leads out of the scene folder (through a link)");
  return dir / name;
}

void add_cloud(NpzWriter& npz, const std::string& prefix, const PointCloud& c) {
  const int64_t n = static_cast<int64_t>(c.size());
  npz.add<float>(prefix + "position", {n, 3}, c.position.empty() ? nullptr : c.position[0].data());
  npz.add<uint8_t>(prefix + "color", {n, 3}, c.color.empty() ? nullptr : c.color[0].data());
  npz.add(prefix + "label", {n}, c.label);
  npz.add(prefix + "confidence", {n}, c.confidence);
  npz.add(prefix + "observations", {n}, c.observations);
  npz.add(prefix + "frame_count", {n}, c.frame_count);
}

// Concatenates clouds (dynamic frames, instances) and returns their offsets.
std::vector<int64_t> concat(const std::vector<const PointCloud*>& clouds, PointCloud& all) {
  std::vector<int64_t> offsets{0};
  for (const auto* c : clouds) {
    for (size_t i = 0; i < c->size(); ++i)
      all.push_back(c->position[i], c->color[i], c->label[i], c->confidence[i], c->observations[i],
                    i < c->frame_count.size() ? c->frame_count[i] : 1);
    offsets.push_back(static_cast<int64_t>(all.size()));
  }
  return offsets;
}

json matrix_json(const Eigen::Matrix4f& m) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(m(r, c));
  return a;
}

Eigen::Matrix4f matrix_from(const json& a, const std::string& file) {
  if (!a.is_array() || a.size() != 16) throw file_error(file, "a 4x4 matrix needs 16 numbers");
  Eigen::Matrix4f m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a[r * 4 + c].get<float>();
  return m;
}

// A sky map's largest height (fusion makes them at most SkyMapBuilder::kMaxWidth / 2): a bound for
// hand-made or hostile files.
constexpr int64_t kMaxSkyHeight = 8192;

template <class T>
std::vector<T> array_of(const NpzArchive& npz, const std::string& name, const std::vector<int64_t>& shape,
                        const std::string& file) {
  const auto& a = npz_require(npz, name, file);
  npz_check_shape(a, shape, name, file);
  return a.values<T>();
}

PointCloud read_cloud(const NpzArchive& npz, const std::string& prefix, const std::string& file) {
  const auto& pos = npz_require(npz, prefix + "position", file);
  npz_check_shape(pos, {-1, 3}, prefix + "position", file);
  const int64_t n = pos.shape[0];
  const auto p = pos.values<float>();
  const auto color = array_of<uint8_t>(npz, prefix + "color", {n, 3}, file);
  const auto label = array_of<uint8_t>(npz, prefix + "label", {n}, file);
  const auto conf = array_of<float>(npz, prefix + "confidence", {n}, file);
  const auto obs = array_of<uint16_t>(npz, prefix + "observations", {n}, file);
  const auto frames = array_of<uint16_t>(npz, prefix + "frame_count", {n}, file);
  PointCloud c;
  c.reserve(n);
  for (int64_t i = 0; i < n; ++i)
    c.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]}, {color[3 * i], color[3 * i + 1], color[3 * i + 2]}, label[i], conf[i],
                obs[i], frames[i]);
  return c;
}

PointCloud slice(const PointCloud& all, int64_t from, int64_t to) {
  PointCloud c;
  c.reserve(static_cast<size_t>(to - from));
  for (int64_t i = from; i < to; ++i)
    c.push_back(all.position[i], all.color[i], all.label[i], all.confidence[i], all.observations[i], all.frame_count[i]);
  return c;
}

void check_offsets(const std::vector<int64_t>& off, size_t groups, size_t total, const std::string& name, const std::string& file) {
  if (off.size() != groups + 1 || off.front() != 0 || static_cast<size_t>(off.back()) != total ||
      !std::is_sorted(off.begin(), off.end()))
    throw file_error(file, name + " does not match the scene.json counts");
}

}  // namespace

void save_scene(const Scene4D& s, const std::filesystem::path& dir) {
  ensure_writable_dir(dir);
  NpzWriter npz;
  add_cloud(npz, "static_", s.static_cloud);
  add_cloud(npz, "predicted_", s.predicted_cloud);

  std::vector<const PointCloud*> frames;
  std::vector<int32_t> dynamic_instance;
  for (const auto& d : s.dynamic_frames) {
    frames.push_back(&d.points);
    dynamic_instance.insert(dynamic_instance.end(), d.instance.begin(), d.instance.end());
  }
  PointCloud dynamic;
  npz.add("dynamic_offsets", {static_cast<int64_t>(frames.size() + 1)}, concat(frames, dynamic));
  add_cloud(npz, "dynamic_", dynamic);
  npz.add("dynamic_instance", {static_cast<int64_t>(dynamic_instance.size())}, dynamic_instance);

  std::vector<const PointCloud*> objects;
  std::vector<float> poses;
  std::vector<double> times;
  std::vector<int32_t> frame_index;
  std::vector<uint8_t> future;
  std::vector<int32_t> predicted_from;  // >= 0: a pose of DynamicInstance::predicted
  std::vector<int64_t> pose_offsets{0};
  auto add_pose = [&](const Eigen::Matrix4f& m, double time, int frame, bool is_future, int from) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) poses.push_back(m(r, c));
    times.push_back(time);
    frame_index.push_back(frame);
    future.push_back(is_future);
    predicted_from.push_back(from);
  };
  for (const auto& inst : s.instances) {
    objects.push_back(&inst.points);
    for (size_t k = 0; k < inst.times.size(); ++k)
      add_pose(inst.object_to_world[k], inst.times[k], k < inst.frame_index.size() ? inst.frame_index[k] : -1,
               k < inst.is_future.size() && inst.is_future[k], -1);
    for (const auto& p : inst.predicted) add_pose(p.object_to_world, p.time, p.frame_index, true, p.predicted_from);
    pose_offsets.push_back(static_cast<int64_t>(times.size()));
  }
  PointCloud object_points;
  npz.add("instance_offsets", {static_cast<int64_t>(objects.size() + 1)}, concat(objects, object_points));
  add_cloud(npz, "instance_", object_points);
  const int64_t t = static_cast<int64_t>(times.size());
  npz.add("instance_pose", {t, 4, 4}, poses);
  npz.add("instance_time", {t}, times);
  npz.add("instance_frame_index", {t}, frame_index);
  npz.add("instance_is_future", {t}, future);
  npz.add("instance_predicted_from", {t}, predicted_from);
  npz.add("instance_pose_offsets", {static_cast<int64_t>(pose_offsets.size())}, pose_offsets);

  const int64_t k = static_cast<int64_t>(s.cameras.size());
  std::vector<float> cam_poses, intrinsics;
  std::vector<int32_t> image_row;
  std::vector<uint8_t> images, camera_future;
  int64_t rows = 0, image_w = 0, image_h = 0;
  for (const auto& c : s.cameras) {
    camera_future.push_back(c.is_future ? 1 : 0);
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) cam_poses.push_back(c.cam_to_world(r, col));
    intrinsics.insert(intrinsics.end(), {c.intrinsics.fx, c.intrinsics.fy, c.intrinsics.cx, c.intrinsics.cy});
    const bool usable = !c.image.empty() && c.image.type() == CV_8UC3 && (rows == 0 || (c.image.cols == image_w && c.image.rows == image_h));
    if (usable) {
      image_w = c.image.cols;
      image_h = c.image.rows;
      const cv::Mat m = c.image.isContinuous() ? c.image : c.image.clone();
      images.insert(images.end(), m.data, m.data + m.total() * 3);
    }
    image_row.push_back(usable ? static_cast<int32_t>(rows++) : -1);
  }
  npz.add("camera_pose", {k, 4, 4}, cam_poses);
  npz.add("camera_intrinsics", {k, 4}, intrinsics);
  npz.add("camera_image", {k}, image_row);
  npz.add("camera_images", {rows, image_h, image_w, 3}, images);
  npz.add("camera_is_future", {k}, camera_future);
  const cv::Mat sky = s.sky.isContinuous() ? s.sky : s.sky.clone();
  if (!sky.empty()) npz.add<uint8_t>("sky_rgba", {sky.rows, sky.cols, 4}, sky.data);

  json j;
  j["format"] = "lfg4d-scene";
  j["version"] = kSceneFormatVersion;
  j["voxel_size"] = s.voxel_size;
  // Which units every position is in, and where the metres came from (optional when read: older scenes
  // are in the model's units).
  j["units"] = s.metric() ? json{{"name", "metres"}, {"from", s.scale_from}}
                          : json{{"name", "model units"}, {"from", "the model's own scale (no camera height)"}};
  j["has_semantics"] = s.has_semantics;
  j["has_motion"] = s.has_motion;
  j["arrays"] = "scene.npz";
  if (!sky.empty())
    j["sky"] = {{"array", "sky_rgba"}, {"projection", "equirectangular"}, {"width", sky.cols}, {"height", sky.rows},
                {"axes", "world directions: column 0 at azimuth -180 deg, the first camera's forward (+z) at the middle "
                         "column; row 0 straight up (-y), the last straight down; colours premultiplied by alpha, 0 where no "
                         "frame saw sky"}};
  j["counts"] = {{"static_points", s.static_cloud.size()}, {"predicted_points", s.predicted_cloud.size()},
                 {"dynamic_points", dynamic.size()}, {"instances", s.instances.size()}, {"cameras", s.cameras.size()}};
  j["windows"] = json::array();
  for (const auto& w : s.windows)
    j["windows"].push_back({{"window", w.window}, {"window_to_world", matrix_json(w.window_to_world)}, {"scale", w.scale},
                            {"residual", std::isfinite(w.residual) ? json(w.residual) : json(nullptr)},
                            {"correspondences", w.correspondences}, {"segment", w.segment}});
  j["cameras"] = json::array();
  for (size_t i = 0; i < s.cameras.size(); ++i) {
    const auto& c = s.cameras[i];
    j["cameras"].push_back({{"window", c.window}, {"frame_index", c.frame_index}, {"time", c.time}, {"is_future", c.is_future},
                            {"predicted_from", c.predicted_from}, {"held_out", c.held_out}, {"width", c.width},
                            {"height", c.height}});
  }
  j["dynamic_frames"] = json::array();
  for (const auto& d : s.dynamic_frames)
    j["dynamic_frames"].push_back({{"frame_index", d.frame_index}, {"time", d.time}, {"is_future", d.is_future},
                                   {"predicted_from", d.predicted_from}, {"points", d.points.size()}});
  j["instances"] = json::array();
  for (const auto& inst : s.instances) {
    // The track, for people and other tools (what is read back is the poses in scene.npz).
    const InstanceTrack t = instance_track(inst);
    json path = json::array();
    for (const auto& p : t.path) path.push_back({p.x(), p.y(), p.z()});
    j["instances"].push_back({{"id", inst.id}, {"label", inst.label}, {"points", inst.points.size()}, {"poses", inst.times.size()},
                              {"first_frame", t.first_frame}, {"last_frame", t.last_frame}, {"track_length", t.length},
                              {"duration", t.duration}, {"speed", t.speed}, {"track", path}});
  }

  // scene.json is the folder's commit record: it goes first and comes back last, so a run killed
  // between the two files leaves no scene.json beside a new scene.npz (an old description paired
  // with new arrays would be taken for a whole scene).
  std::error_code ec;
  std::filesystem::remove(dir / "scene.json", ec);
  npz.write(dir / "scene.npz");
  write_file_atomic(dir / "scene.json", j.dump(1) + "\n");
}

Scene4D load_scene(const std::filesystem::path& dir) {
  const auto json_path = dir / "scene.json";
  const std::string jfile = json_path.string();
  if (!std::filesystem::exists(json_path)) throw file_error(jfile, "not found (not a scene folder written by lfg4d fuse or run)");
  const json j = json::parse(read_text_file(json_path), nullptr, false);
  if (!j.is_object() || !j.contains("format") || j["format"] != "lfg4d-scene")
    throw file_error(jfile, "not an lfg4d scene description");
  if (!j.contains("version") || j["version"] != kSceneFormatVersion)
    throw file_error(jfile, "scene format version " + printable_excerpt(j.contains("version") ? j["version"].dump() : "none") +
                                " is not supported (this lfg4d reads version " + std::to_string(kSceneFormatVersion) + ")");
  const std::string file = scene_arrays_path(dir, j, jfile).string();
  const NpzArchive npz = read_npz(file);
  // Integer fields: a float or an out-of-range number is a malformed description, not an int.
  auto whole = [&](const json& v, int64_t lo = INT32_MIN, int64_t hi = INT32_MAX) {
    if (!json_integer_in(v, lo, hi)) throw file_error(jfile, "malformed scene description: " + printable_excerpt(v.dump()) +
                                                                  " is not a whole number in " + std::to_string(lo) + ".." +
                                                                  std::to_string(hi));
    return static_cast<int>(v.get<int64_t>());
  };
  Scene4D s;
  try {
    s.voxel_size = j.at("voxel_size").get<float>();
    if (j.contains("units") && j["units"].is_object() && j["units"].value("name", "") == "metres") {
      s.metres_per_unit = 1;
      s.scale_from = j["units"].value("from", "");
    }
    s.has_semantics = j.at("has_semantics").get<bool>();
    s.has_motion = j.at("has_motion").get<bool>();
    s.static_cloud = read_cloud(npz, "static_", file);
    s.predicted_cloud = read_cloud(npz, "predicted_", file);

    for (const auto& w : j.at("windows")) {
      WindowAlignment a;
      a.window = whole(w.at("window"));
      a.window_to_world = matrix_from(w.at("window_to_world"), jfile);
      a.scale = w.at("scale").get<double>();
      a.residual = w.at("residual").is_null() ? std::nan("") : w.at("residual").get<double>();
      a.correspondences = whole(w.at("correspondences"));
      a.segment = w.contains("segment") ? whole(w["segment"]) : 0;
      s.windows.push_back(a);
    }

    const auto& jd = j.at("dynamic_frames");
    const PointCloud dynamic = read_cloud(npz, "dynamic_", file);
    const auto dyn_off = array_of<int64_t>(npz, "dynamic_offsets", {static_cast<int64_t>(jd.size() + 1)}, file);
    check_offsets(dyn_off, jd.size(), dynamic.size(), "dynamic_offsets", file);
    const auto dyn_inst = array_of<int32_t>(npz, "dynamic_instance", {static_cast<int64_t>(dynamic.size())}, file);
    for (size_t f = 0; f < jd.size(); ++f) {
      DynamicFrame d;
      d.frame_index = whole(jd[f].at("frame_index"));
      d.time = jd[f].at("time").get<double>();
      d.is_future = jd[f].at("is_future").get<bool>();
      d.predicted_from = whole(jd[f].at("predicted_from"));
      d.points = slice(dynamic, dyn_off[f], dyn_off[f + 1]);
      d.instance.assign(dyn_inst.begin() + dyn_off[f], dyn_inst.begin() + dyn_off[f + 1]);
      s.dynamic_frames.push_back(std::move(d));
    }

    const auto& ji = j.at("instances");
    const int64_t ni = static_cast<int64_t>(ji.size());
    const PointCloud objects = read_cloud(npz, "instance_", file);
    const auto obj_off = array_of<int64_t>(npz, "instance_offsets", {ni + 1}, file);
    check_offsets(obj_off, ji.size(), objects.size(), "instance_offsets", file);
    const auto pose_off = array_of<int64_t>(npz, "instance_pose_offsets", {ni + 1}, file);
    const auto& pose_array = npz_require(npz, "instance_pose", file);
    npz_check_shape(pose_array, {-1, 4, 4}, "instance_pose", file);
    const int64_t t = pose_array.shape[0];
    check_offsets(pose_off, ji.size(), static_cast<size_t>(t), "instance_pose_offsets", file);
    const auto poses = pose_array.values<float>();
    const auto times = array_of<double>(npz, "instance_time", {t}, file);
    const auto frame_index = array_of<int32_t>(npz, "instance_frame_index", {t}, file);
    const auto future = array_of<uint8_t>(npz, "instance_is_future", {t}, file);
    // Absent in scenes written before predicted instance poses existed: every pose is then a track key.
    const auto predicted_from = npz.count("instance_predicted_from") ? array_of<int32_t>(npz, "instance_predicted_from", {t}, file)
                                                                      : std::vector<int32_t>(static_cast<size_t>(t), -1);
    for (int64_t i = 0; i < ni; ++i) {
      DynamicInstance inst;
      inst.id = whole(ji[i].at("id"));
      inst.label = static_cast<uint8_t>(whole(ji[i].at("label"), 0, 255));
      inst.points = slice(objects, obj_off[i], obj_off[i + 1]);
      for (int64_t k = pose_off[i]; k < pose_off[i + 1]; ++k) {
        Eigen::Matrix4f m;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) m(r, c) = poses[k * 16 + r * 4 + c];
        if (future[k] && predicted_from[k] >= 0) {
          inst.predicted.push_back({times[k], frame_index[k], predicted_from[k], m});
          continue;
        }
        inst.object_to_world.push_back(m);
        inst.times.push_back(times[k]);
        inst.frame_index.push_back(frame_index[k]);
        inst.is_future.push_back(future[k] != 0);
      }
      s.instances.push_back(std::move(inst));
    }

    const auto& jc = j.at("cameras");
    const int64_t k = static_cast<int64_t>(jc.size());
    const auto cam_pose = array_of<float>(npz, "camera_pose", {k, 4, 4}, file);
    const auto intr = array_of<float>(npz, "camera_intrinsics", {k, 4}, file);
    const auto image_row = array_of<int32_t>(npz, "camera_image", {k}, file);
    const auto& images = npz_require(npz, "camera_images", file);
    npz_check_shape(images, {-1, -1, -1, 3}, "camera_images", file);
    for (int64_t i = 0; i < k; ++i) {
      SceneCamera c;
      c.window = whole(jc[i].at("window"));
      c.frame_index = whole(jc[i].at("frame_index"));
      c.time = jc[i].at("time").get<double>();
      c.is_future = jc[i].at("is_future").get<bool>();
      c.predicted_from = whole(jc[i].at("predicted_from"));
      // Optional: scenes written before held-out frames existed have none.
      c.held_out = jc[i].contains("held_out") && jc[i].at("held_out").get<bool>();
      c.width = whole(jc[i].at("width"));
      c.height = whole(jc[i].at("height"));
      for (int r = 0; r < 4; ++r)
        for (int col = 0; col < 4; ++col) c.cam_to_world(r, col) = cam_pose[i * 16 + r * 4 + col];
      c.intrinsics = {intr[i * 4], intr[i * 4 + 1], intr[i * 4 + 2], intr[i * 4 + 3]};
      if (image_row[i] >= 0) {
        if (image_row[i] >= images.shape[0]) throw file_error(file, "camera_image refers past camera_images");
        const int h = static_cast<int>(images.shape[1]), w = static_cast<int>(images.shape[2]);
        c.image = cv::Mat(h, w, CV_8UC3);
        std::memcpy(c.image.data, images.data.data() + static_cast<size_t>(image_row[i]) * h * w * 3, static_cast<size_t>(h) * w * 3);
      }
      s.cameras.push_back(std::move(c));
    }
    // Optional: scenes written before the sky map have none.
    if (npz.count("sky_rgba")) {
      const auto& sky = npz_require(npz, "sky_rgba", file);
      npz_check_shape(sky, {-1, -1, 4}, "sky_rgba", file);
      if (sky.shape[0] > kMaxSkyHeight || sky.shape[1] > 2 * kMaxSkyHeight)
        throw file_error(file, "sky_rgba is " + std::to_string(sky.shape[1]) + "x" + std::to_string(sky.shape[0]) +
                                   ", larger than a sky map can be (" + std::to_string(2 * kMaxSkyHeight) + "x" +
                                   std::to_string(kMaxSkyHeight) + ")");
      const auto values = sky.values<uint8_t>();
      s.sky = cv::Mat(static_cast<int>(sky.shape[0]), static_cast<int>(sky.shape[1]), CV_8UC4);
      std::copy(values.begin(), values.end(), s.sky.data);
    }
  } catch (const json::exception& e) {
    // nlohmann's messages start with an internal tag, "[json.exception.type_error.302] ".
    const std::string what = e.what();
    const size_t tag_end = what.find("] ");
    throw file_error(jfile, "malformed scene description: " + (tag_end == std::string::npos ? what : what.substr(tag_end + 2)));
  }
  return s;
}

}  // namespace lfg::fusion
