#include "recon/prediction_frames.h"

#include <algorithm>

#include "recon/error.h"
#include "recon/npy_header.h"
#include "recon/npz.h"
#include "recon/prediction_io.h"
#include "recon/semantics.h"

namespace lfg {
namespace {

// The per-pixel maps a prediction file may hold, with their values per pixel ("depth" is local_points' z).
struct MapKind {
  const char* name;
  int channels;
};
constexpr MapKind kMaps[] = {{"local_points", 3}, {"points", 3},  {"conf", 1},     {"motion", 1},
                             {"semantics", kNumClasses}, {"segmentation", 1}, {"instance", 1}, {"images", 3}};

// Bytes read for a map's .npy header: numpy's and lfg4d's are 128 or less; a longer one is refused as truncated.
constexpr uint64_t kHeaderBytes = 4096;

bool is_map(const std::string& name) {
  for (const MapKind& m : kMaps)
    if (name == m.name) return true;
  return false;
}

// A stored member's dtype and shape, and where its data start in the file, read without its data.
NpyArray header_of(ZipReader& zip, const ZipEntry& m, const std::string& where, uint64_t& data_at) {
  if (m.method != 0)
    throw file_error(where, "array '" + m.name + "' is compressed: only a stored archive (as lfg4d writes) is read a frame at a time");
  const auto start = zip.read(m.data_at, std::min<uint64_t>(m.csize, kHeaderBytes));
  size_t offset = 0;
  const NpyArray a = npy_description(start.data(), start.size(), where + ":" + m.name, offset);
  if (static_cast<uint64_t>(a.count()) * a.item_size() != m.csize - offset)
    throw file_error(where, "array '" + m.name + "' holds another number of bytes than its shape says");
  data_at = m.data_at + offset;
  return a;
}

template <class T>
void assign(std::vector<T>& out, const std::string& dtype, std::vector<uint8_t>&& bytes, size_t count) {
  const NpyArray slice{dtype, {static_cast<int64_t>(count)}, std::move(bytes)};
  out = slice.values<T>();
}

}  // namespace

PredictionFrames::PredictionFrames(const std::filesystem::path& path) : where_(path.string()), zip_(path, "an .npz archive") {
  NpzArchive small;  // every array but the maps, whose shapes alone go in
  std::map<std::string, std::pair<std::string, uint64_t>> at;  // map name -> dtype, data offset
  for (const ZipEntry& m : zip_.members()) {
    std::string name = m.name;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    if (name == "depth") continue;
    if (!is_map(name)) {
      const auto bytes = zip_.bytes(m);
      small[name] = parse_npy(bytes.data(), bytes.size(), where_ + ":" + name);
      continue;
    }
    uint64_t data_at = 0;
    small[name] = header_of(zip_, m, where_, data_at);
    at[name] = {small[name].dtype, data_at};
  }
  Prediction header = read_prediction_header(small, where_);
  width_ = header.width;
  height_ = header.height;
  const int64_t k = static_cast<int64_t>(header.frames.size()), h = height_, w = width_;
  for (const MapKind& kind : kMaps) {
    auto it = at.find(kind.name);
    if (it == at.end()) continue;
    std::vector<int64_t> shape{k, h, w};
    if (kind.channels > 1) shape.push_back(kind.channels);
    npz_check_shape(small[kind.name], shape, kind.name, where_);
    npy_item_size(it->second.first, where_ + ":" + kind.name);
    maps_[kind.name] = {it->second.first, it->second.second, static_cast<uint64_t>(h * w * kind.channels)};
  }
  frames_ = std::move(header.frames);
}

PredictedFrame PredictionFrames::frame(size_t k) const {
  if (k >= frames_.size()) throw file_error(where_, "has no frame " + std::to_string(k));
  PredictedFrame f = frames_[k];
  const size_t pixels = static_cast<size_t>(width_) * height_;
  auto bytes_of = [&](const Map& m) {
    const uint64_t size = m.per_frame * npy_item_size(m.dtype, where_);
    std::lock_guard<std::mutex> lock(read_);
    return zip_.read(m.data_at + k * size, size);
  };
  auto read = [&](const char* name, auto& member) {
    auto it = maps_.find(name);
    if (it == maps_.end()) return false;
    assign(member, it->second.dtype, bytes_of(it->second), it->second.per_frame);
    return true;
  };
  read("local_points", f.local_points);
  if (!read("points", f.world_points)) update_world_points(f);
  if (!read("conf", f.confidence)) f.confidence.assign(pixels, 1.0f);
  read("motion", f.motion);
  if (!read("semantics", f.semantics)) {
    std::vector<uint8_t> labels;
    if (read("segmentation", labels)) one_hot_semantics(labels.data(), pixels, f.semantics, where_);
  }
  read("instance", f.instance);
  read("images", f.image);
  return f;
}

}  // namespace lfg
