#include "recon/prediction_io.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>
#include <nlohmann/json.hpp>

#include "recon/half_float.h"
#include "recon/npz.h"
#include "recon/semantics.h"

namespace lfg {
namespace {

// Bounds on what a prediction file may say, so later index arithmetic cannot overflow.
constexpr int kMaxFrameNumber = 1 << 30;
constexpr int64_t kMaxSide = 1 << 15;

// Whether any frame has MEMBER; throws naming the first frame whose MEMBER is not PER_FRAME values.
template <class T>
bool present(const Prediction& p, std::vector<T> PredictedFrame::*member, size_t per_frame, const std::string& name) {
  bool any = false;
  for (const auto& f : p.frames) any |= !(f.*member).empty();
  if (!any) return false;
  for (const auto& f : p.frames)
    if ((f.*member).size() != per_frame)
      throw Error("prediction frame " + std::to_string(f.frame_index) + ": '" + name + "' has " +
                  std::to_string((f.*member).size()) + " values, expected " + std::to_string(per_frame));
  return true;
}

// Splits a [K, ...] array over the frames' MEMBER, then frees the array: a loaded prediction is held
// once, not twice (the archive's copy goes as the frames fill).
template <class T>
void unstack(NpyArray& a, std::vector<PredictedFrame>& frames, std::vector<T> PredictedFrame::*member) {
  const size_t per = static_cast<size_t>(a.count()) / std::max<size_t>(1, frames.size());
  if (a.is<T>()) {  // the file's type: straight from its bytes
    const T* all = reinterpret_cast<const T*>(a.data.data());
    for (size_t i = 0; i < frames.size(); ++i) (frames[i].*member).assign(all + i * per, all + (i + 1) * per);
  } else {
    const auto all = a.values<T>();
    for (size_t i = 0; i < frames.size(); ++i)
      (frames[i].*member).assign(all.begin() + i * per, all.begin() + (i + 1) * per);
  }
  std::vector<uint8_t>().swap(a.data);
}

// A frame's values of one array: a pointer into the frame, or into SCRATCH when they are derived.
template <class T>
using FrameValues = std::function<std::pair<const T*, size_t>(const PredictedFrame& f, std::vector<T>& scratch)>;

// The array of every frame's VALUES, handed to the archive one frame at a time when it is written: the
// clip's maps are never stacked into a second copy of the prediction (a 10-minute clip's is gigabytes).
template <class T>
void add_frames(NpzWriter& npz, const Prediction& p, const std::string& name, std::vector<int64_t> shape, FrameValues<T> values) {
  npz.add_chunks(name, npy_dtype<T>(), std::move(shape), [&p, values](const ZipWriter::Sink& sink) {
    std::vector<T> scratch;
    for (const auto& f : p.frames) {
      const auto [data, n] = values(f, scratch);
      sink(data, n * sizeof(T));
    }
  });
}

// A float map as '<f4', or as '<f2' (round to nearest even) with half_maps.
void add_map(NpzWriter& npz, const Prediction& p, const std::string& name, std::vector<int64_t> shape,
             FrameValues<float> values, bool half_maps) {
  if (!half_maps) return add_frames<float>(npz, p, name, std::move(shape), std::move(values));
  npz.add_chunks(name, "<f2", std::move(shape), [&p, values](const ZipWriter::Sink& sink) {
    std::vector<float> scratch;
    std::vector<uint8_t> half;
    for (const auto& f : p.frames) {
      const auto [data, n] = values(f, scratch);
      half.resize(n * 2);
      for (size_t i = 0; i < n; ++i) {
        const uint16_t bits = float_to_half(data[i]);
        half[2 * i] = static_cast<uint8_t>(bits & 0xff);
        half[2 * i + 1] = static_cast<uint8_t>(bits >> 8);
      }
      sink(half.data(), half.size());
    }
  });
}

// A frame's own vector MEMBER, as it is.
template <class T>
FrameValues<T> member_values(std::vector<T> PredictedFrame::*member) {
  return [member](const PredictedFrame& f, std::vector<T>&) { return std::make_pair((f.*member).data(), (f.*member).size()); };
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
  if (present(p, &PredictedFrame::local_points, hw * 3, "local_points")) {
    add_map(npz, p, "local_points", {k, h, w, 3}, member_values(&PredictedFrame::local_points), half_maps);
    add_map(npz, p, "depth", {k, h, w},
            [hw](const PredictedFrame& f, std::vector<float>& depth) {
              depth.resize(hw);
              for (size_t i = 0; i < hw; ++i) depth[i] = f.local_points[i * 3 + 2];
              return std::make_pair<const float*, size_t>(depth.data(), depth.size());
            },
            half_maps);
  }
  if (present(p, &PredictedFrame::world_points, hw * 3, "world_points"))
    add_map(npz, p, "points", {k, h, w, 3}, member_values(&PredictedFrame::world_points), half_maps);
  if (present(p, &PredictedFrame::confidence, hw, "confidence"))
    add_map(npz, p, "conf", {k, h, w}, member_values(&PredictedFrame::confidence), half_maps);
  if (present(p, &PredictedFrame::motion, hw, "motion"))
    add_map(npz, p, "motion", {k, h, w}, member_values(&PredictedFrame::motion), half_maps);
  if (present(p, &PredictedFrame::semantics, hw * kNumClasses, "semantics")) {
    if (p.kind == Prediction::Kind::Prediction)
      add_map(npz, p, "semantics", {k, h, w, kNumClasses}, member_values(&PredictedFrame::semantics), half_maps);
    add_frames<uint8_t>(npz, p, "segmentation", {k, h, w}, [hw](const PredictedFrame& f, std::vector<uint8_t>& labels) {
      labels.resize(hw);
      for (size_t px = 0; px < hw; ++px) labels[px] = f.label(px);
      return std::make_pair<const uint8_t*, size_t>(labels.data(), labels.size());
    });
  }
  if (present(p, &PredictedFrame::instance, hw, "instance"))
    add_frames(npz, p, "instance", {k, h, w}, member_values(&PredictedFrame::instance));
  if (present(p, &PredictedFrame::image, hw * 3, "image"))
    add_frames(npz, p, "images", {k, h, w, 3}, member_values(&PredictedFrame::image));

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

Prediction read_prediction_header(const NpzArchive& npz, const std::string& file) {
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
  p.frames.resize(k);
  const auto pose_values = poses.values<float>();
  for (int64_t i = 0; i < k; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p.frames[i].cam_to_world(r, c) = pose_values[i * 16 + r * 4 + c];
  auto optional = [&](const char* name, std::vector<int64_t> shape) -> const NpyArray* {
    auto it = npz.find(name);
    if (it == npz.end()) return nullptr;
    npz_check_shape(it->second, shape, name, file);
    return &it->second;
  };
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

void one_hot_semantics(const uint8_t* labels, size_t pixels, std::vector<float>& semantics, const std::string& file) {
  semantics.assign(pixels * kNumClasses, 0.0f);
  for (size_t px = 0; px < pixels; ++px) {
    if (labels[px] >= kNumClasses)
      throw file_error(file, "segmentation holds class " + std::to_string(labels[px]) + " (valid: 0..6)");
    semantics[px * kNumClasses + labels[px]] = 1.0f;
  }
}

Prediction load_prediction(const std::filesystem::path& path) {
  const std::string file = path.string();
  NpzArchive npz = read_npz(path);
  Prediction p = read_prediction_header(npz, file);
  const int64_t k = static_cast<int64_t>(p.frames.size()), h = p.height, w = p.width;
  NpyArray& local = npz.at("local_points");
  unstack(local, p.frames, &PredictedFrame::local_points);

  auto optional = [&](const char* name, std::vector<int64_t> shape) -> NpyArray* {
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
    for (int64_t i = 0; i < k; ++i) one_hot_semantics(&labels[i * p.pixels()], p.pixels(), p.frames[i].semantics, file);
  }
  if (auto a = optional("instance", {k, h, w})) unstack(*a, p.frames, &PredictedFrame::instance);
  if (auto a = optional("images", {k, h, w, 3})) unstack(*a, p.frames, &PredictedFrame::image);
  return p;
}

}  // namespace lfg
