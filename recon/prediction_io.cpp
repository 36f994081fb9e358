#include "recon/prediction_io.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "recon/half_float.h"
#include "recon/npz.h"
#include "recon/semantics.h"

namespace lfg {
namespace {

// Bounds on what a prediction file may say, so later index arithmetic cannot overflow.
constexpr int kMaxFrameNumber = 1 << 30;
constexpr int64_t kMaxSide = 1 << 15;

// Stacks one per-frame vector member into a [K, ...] array; returns false when no frame has it.
template <class T>
bool stack(const Prediction& p, std::vector<T> PredictedFrame::*member, size_t per_frame, std::vector<T>& out,
           const std::string& name) {
  bool any = false;
  for (const auto& f : p.frames) any |= !(f.*member).empty();
  if (!any) return false;
  out.clear();
  out.reserve(per_frame * p.frames.size());
  for (const auto& f : p.frames) {
    const auto& v = f.*member;
    if (v.size() != per_frame)
      throw Error("prediction frame " + std::to_string(f.frame_index) + ": '" + name + "' has " +
                  std::to_string(v.size()) + " values, expected " + std::to_string(per_frame));
    out.insert(out.end(), v.begin(), v.end());
  }
  return true;
}

template <class T>
void unstack(const NpyArray& a, std::vector<PredictedFrame>& frames, std::vector<T> PredictedFrame::*member) {
  const auto all = a.values<T>();
  const size_t per = all.size() / std::max<size_t>(1, frames.size());
  for (size_t i = 0; i < frames.size(); ++i)
    (frames[i].*member).assign(all.begin() + i * per, all.begin() + (i + 1) * per);
}

// A float map as '<f4', or as '<f2' (round to nearest even) with half_maps.
void add_map(NpzWriter& npz, const std::string& name, std::vector<int64_t> shape, const std::vector<float>& values,
             bool half_maps) {
  if (!half_maps) return npz.add(name, std::move(shape), values);
  NpyArray a{"<f2", std::move(shape), {}};
  a.data.resize(values.size() * 2);
  for (size_t i = 0; i < values.size(); ++i) {
    const uint16_t bits = float_to_half(values[i]);
    a.data[2 * i] = static_cast<uint8_t>(bits & 0xff);
    a.data[2 * i + 1] = static_cast<uint8_t>(bits >> 8);
  }
  npz.add(name, std::move(a));
}

}  // namespace

void save_prediction(const Prediction& p, const std::filesystem::path& path, bool half_maps) {
  const int64_t k = static_cast<int64_t>(p.frames.size()), h = p.height, w = p.width;
  const size_t hw = p.pixels();
  NpzWriter npz;
  npz.add<int32_t>("format_version", {}, std::vector<int32_t>{kPredictionFormatVersion});
  npz.add_string("kind", p.kind == Prediction::Kind::GroundTruth ? "ground_truth" : "prediction");
  npz.add_string("meta", nlohmann::json{{"width", p.width}, {"height", p.height}, {"observed", p.observed},
                                        {"future", p.future}, {"model", p.model}, {"options", p.options}}
                             .dump());
  std::vector<float> f32;
  if (stack(p, &PredictedFrame::local_points, hw * 3, f32, "local_points")) {
    add_map(npz, "local_points", {k, h, w, 3}, f32, half_maps);
    std::vector<float> depth(hw * k);
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = f32[i * 3 + 2];
    add_map(npz, "depth", {k, h, w}, depth, half_maps);
  }
  if (stack(p, &PredictedFrame::world_points, hw * 3, f32, "world_points"))
    add_map(npz, "points", {k, h, w, 3}, f32, half_maps);
  if (stack(p, &PredictedFrame::confidence, hw, f32, "confidence")) add_map(npz, "conf", {k, h, w}, f32, half_maps);
  if (stack(p, &PredictedFrame::motion, hw, f32, "motion")) add_map(npz, "motion", {k, h, w}, f32, half_maps);
  if (stack(p, &PredictedFrame::semantics, hw * kNumClasses, f32, "semantics")) {
    if (p.kind == Prediction::Kind::Prediction) add_map(npz, "semantics", {k, h, w, kNumClasses}, f32, half_maps);
    std::vector<uint8_t> labels(hw * k);
    for (size_t i = 0; i < p.frames.size(); ++i)
      for (size_t px = 0; px < hw; ++px) labels[i * hw + px] = p.frames[i].label(px);
    npz.add("segmentation", {k, h, w}, labels);
  }
  std::vector<int32_t> i32;
  if (stack(p, &PredictedFrame::instance, hw, i32, "instance")) npz.add("instance", {k, h, w}, i32);
  std::vector<uint8_t> u8;
  if (stack(p, &PredictedFrame::image, hw * 3, u8, "image")) npz.add("images", {k, h, w, 3}, u8);

  std::vector<float> poses, intr;
  std::vector<int32_t> window, frame_index, predicted_from;
  std::vector<double> time;
  std::vector<uint8_t> future;
  for (const auto& f : p.frames) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) poses.push_back(f.cam_to_world(r, c));
    const Eigen::Matrix3f km = f.intrinsics.matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) intr.push_back(km(r, c));
    window.push_back(f.window);
    frame_index.push_back(f.frame_index);
    predicted_from.push_back(f.predicted_from);
    time.push_back(f.time);
    future.push_back(f.is_future ? 1 : 0);
  }
  npz.add("camera_poses", {k, 4, 4}, poses);
  npz.add("intrinsics", {k, 3, 3}, intr);
  npz.add("window", {k}, window);
  npz.add("frame_index", {k}, frame_index);
  npz.add("predicted_from", {k}, predicted_from);
  npz.add("time", {k}, time);
  npz.add<bool>("is_future", {k}, reinterpret_cast<const bool*>(future.data()));
  npz.write(path);
}

Prediction load_prediction(const std::filesystem::path& path) {
  const std::string file = path.string();
  const NpzArchive npz = read_npz(path);
  Prediction p;
  if (auto it = npz.find("format_version"); it != npz.end()) {
    if (it->second.count() != 1) throw file_error(file, "format_version is not a single number");
    const int v = it->second.values<int32_t>()[0];
    if (v != kPredictionFormatVersion)
      throw file_error(file, "prediction format version " + std::to_string(v) + " is not supported (this lfg4d reads version " +
                                 std::to_string(kPredictionFormatVersion) + ")");
  }
  if (auto it = npz.find("kind"); it != npz.end())
    p.kind = npz_string(it->second) == "ground_truth" ? Prediction::Kind::GroundTruth : Prediction::Kind::Prediction;
  if (auto it = npz.find("meta"); it != npz.end()) {
    const auto meta = nlohmann::json::parse(npz_string(it->second), nullptr, false);
    if (meta.is_object()) {
      // Each key only when it has the right type and range: the meta is advisory.
      auto count = [&](const char* key, int& value) {
        if (meta.contains(key) && meta[key].is_number_integer() && meta[key].get<int64_t>() >= 0 &&
            meta[key].get<int64_t>() <= kMaxFrameNumber)
          value = meta[key].get<int>();
      };
      auto text = [&](const char* key, std::string& value) {
        if (meta.contains(key) && meta[key].is_string()) value = meta[key].get<std::string>();
      };
      count("observed", p.observed);
      count("future", p.future);
      text("model", p.model);
      text("options", p.options);
    }
  }
  const auto& poses = npz_require(npz, "camera_poses", file);
  npz_check_shape(poses, {-1, 4, 4}, "camera_poses", file);
  const int64_t k = poses.shape[0];
  if (k == 0) throw file_error(file, "holds no frames");
  const auto& local = npz_require(npz, "local_points", file);
  npz_check_shape(local, {k, -1, -1, 3}, "local_points", file);
  if (local.shape[1] < 1 || local.shape[2] < 1 || local.shape[1] > kMaxSide || local.shape[2] > kMaxSide)
    throw file_error(file, "local_points has frames of " + std::to_string(local.shape[2]) + "x" +
                               std::to_string(local.shape[1]) + " pixels (each side must be 1.." +
                               std::to_string(kMaxSide) + ")");
  p.height = static_cast<int>(local.shape[1]);
  p.width = static_cast<int>(local.shape[2]);
  const int64_t h = p.height, w = p.width;
  p.frames.resize(k);

  const auto pose_values = poses.values<float>();
  for (int64_t i = 0; i < k; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p.frames[i].cam_to_world(r, c) = pose_values[i * 16 + r * 4 + c];
  unstack(local, p.frames, &PredictedFrame::local_points);

  auto optional = [&](const char* name, std::vector<int64_t> shape) -> const NpyArray* {
    auto it = npz.find(name);
    if (it == npz.end()) return nullptr;
    npz_check_shape(it->second, shape, name, file);
    return &it->second;
  };
  if (auto a = optional("points", {k, h, w, 3})) unstack(*a, p.frames, &PredictedFrame::world_points);
  else for (auto& f : p.frames) update_world_points(f);
  if (auto a = optional("conf", {k, h, w})) unstack(*a, p.frames, &PredictedFrame::confidence);
  else for (auto& f : p.frames) f.confidence.assign(p.pixels(), 1.0f);
  if (auto a = optional("motion", {k, h, w})) unstack(*a, p.frames, &PredictedFrame::motion);
  if (auto a = optional("semantics", {k, h, w, kNumClasses})) {
    unstack(*a, p.frames, &PredictedFrame::semantics);
  } else if (auto s = optional("segmentation", {k, h, w})) {
    const auto labels = s->values<uint8_t>();
    for (int64_t i = 0; i < k; ++i) {
      auto& sem = p.frames[i].semantics;
      sem.assign(p.pixels() * kNumClasses, 0.0f);
      for (size_t px = 0; px < p.pixels(); ++px) {
        const uint8_t c = labels[i * p.pixels() + px];
        if (c >= kNumClasses) throw file_error(file, "segmentation holds class " + std::to_string(c) + " (valid: 0..6)");
        sem[px * kNumClasses + c] = 1.0f;
      }
    }
  }
  if (auto a = optional("instance", {k, h, w})) unstack(*a, p.frames, &PredictedFrame::instance);
  if (auto a = optional("images", {k, h, w, 3})) unstack(*a, p.frames, &PredictedFrame::image);
  if (auto a = optional("intrinsics", {k, 3, 3})) {
    const auto v = a->values<float>();
    for (int64_t i = 0; i < k; ++i) p.frames[i].intrinsics = {v[i * 9 + 0], v[i * 9 + 4], v[i * 9 + 2], v[i * 9 + 5]};
  }
  auto per_frame = [&](const char* name, auto setter) {
    if (auto a = optional(name, {k})) {
      const auto v = a->values<double>();
      for (int64_t i = 0; i < k; ++i) setter(p.frames[i], v[i]);
    }
  };
  // Frame numbers index arrays later: whole numbers in lowest..kMaxFrameNumber, or the file is refused.
  auto frame_number = [&](const char* name, double v, int lowest) {
    if (!(v >= lowest && v <= kMaxFrameNumber && v == std::floor(v))) {
      char shown[32];
      std::snprintf(shown, sizeof shown, "%g", v);
      throw file_error(file, std::string(name) + " holds " + shown + ", not a whole number in " +
                                 std::to_string(lowest) + ".." + std::to_string(kMaxFrameNumber));
    }
    return static_cast<int>(v);
  };
  for (int64_t i = 0; i < k; ++i) p.frames[i].frame_index = static_cast<int>(i);
  per_frame("window", [&](PredictedFrame& f, double v) { f.window = frame_number("window", v, 0); });
  per_frame("frame_index", [&](PredictedFrame& f, double v) { f.frame_index = frame_number("frame_index", v, 0); });
  per_frame("predicted_from",
            [&](PredictedFrame& f, double v) { f.predicted_from = frame_number("predicted_from", v, -1); });
  per_frame("time", [](PredictedFrame& f, double v) { f.time = v; });
  per_frame("is_future", [](PredictedFrame& f, double v) { f.is_future = v != 0; });
  if (p.observed == 0) {
    p.observed = static_cast<int>(k);
    p.future = 0;
  }
  return p;
}

}  // namespace lfg
