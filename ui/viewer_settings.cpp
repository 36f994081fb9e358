#include "ui/viewer_settings.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "recon/atomic_file.h"
#include "recon/file_read.h"

namespace lfg::ui {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json layers_json(const render::LayerOptions& l) {
  return {{"static_cloud", l.static_cloud},       {"predicted_cloud", l.predicted_cloud},
          {"dynamic", l.dynamic},                 {"as_splats", l.as_splats},
          {"cameras", l.cameras},                 {"all_frustums", l.all_frustums},
          {"trajectory", l.trajectory},           {"instances", l.instances},
          {"grid", l.grid},                       {"color", static_cast<int>(l.color)},
          {"sky", l.sky},
          {"frames", static_cast<int>(l.frames)}, {"confidence_threshold", l.confidence_threshold},
          {"point_size", l.point_size},           {"splat_scale", l.splat_scale},
          {"max_distance", l.max_distance},       {"hidden_classes", l.hidden_classes.to_ulong()}};
}

// Reads KEY into VALUE when present and of the right type; anything else keeps the default.
template <typename T>
void read(const json& j, const char* key, T& value) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if constexpr (std::is_same_v<T, bool>) {
    if (it->is_boolean()) value = it->get<bool>();
  } else {
    if (it->is_number()) value = it->get<T>();
  }
}

// An enum stored as its index, kept only when it names one of COUNT values.
template <typename E>
void read_enum(const json& j, const char* key, E& value, size_t count) {
  int index = static_cast<int>(value);
  read(j, key, index);
  if (index >= 0 && static_cast<size_t>(index) < count) value = static_cast<E>(index);
}

render::LayerOptions layers_from(const json& j) {
  render::LayerOptions l;
  if (!j.is_object()) return l;
  read(j, "static_cloud", l.static_cloud);
  read(j, "predicted_cloud", l.predicted_cloud);
  read(j, "dynamic", l.dynamic);
  read(j, "as_splats", l.as_splats);
  read(j, "cameras", l.cameras);
  read(j, "all_frustums", l.all_frustums);
  read(j, "trajectory", l.trajectory);
  read(j, "instances", l.instances);
  read(j, "grid", l.grid);
  read(j, "sky", l.sky);
  read_enum(j, "color", l.color, render::kPointColoringLabels.size());
  read_enum(j, "frames", l.frames, render::kFrameFilterLabels.size());
  read(j, "confidence_threshold", l.confidence_threshold);
  l.confidence_threshold = std::clamp(l.confidence_threshold, 0.0f, 1.0f);
  read(j, "point_size", l.point_size);
  l.point_size = std::clamp(l.point_size, 1.0f, 10.0f);
  read(j, "splat_scale", l.splat_scale);
  l.splat_scale = std::clamp(l.splat_scale, 0.1f, 4.0f);
  read(j, "max_distance", l.max_distance);
  l.max_distance = std::max(l.max_distance, 0.0f);
  unsigned long hidden = l.hidden_classes.to_ulong();
  read(j, "hidden_classes", hidden);
  l.hidden_classes = std::bitset<kNumClasses>(hidden);
  return l;
}

// A panel's box as [x, y, w, h]; one that is not four finite numbers with a positive size is dropped
// (the panel starts in its slot).
json panels_json(const std::map<std::string, PanelRect>& panels) {
  json j = json::object();
  for (const auto& [name, r] : panels) j[name] = {r.x, r.y, r.w, r.h};
  return j;
}

std::map<std::string, PanelRect> panels_from(const json& j) {
  std::map<std::string, PanelRect> panels;
  if (!j.is_object()) return panels;
  for (const auto& [name, box] : j.items()) {
    if (!box.is_array() || box.size() != 4) continue;
    float v[4];
    bool ok = true;
    for (size_t i = 0; i < 4; ++i) {
      ok = ok && box[i].is_number() && std::isfinite(box[i].get<double>());
      v[i] = ok ? box[i].get<float>() : 0;
    }
    if (ok && v[2] > 0 && v[3] > 0) panels[name] = {v[0], v[1], v[2], v[3]};
  }
  return panels;
}

}  // namespace

void remember_recent(std::vector<std::string>& recent, const fs::path& path) {
  std::error_code ec;
  const std::string text = fs::absolute(path, ec).lexically_normal().string();
  recent.erase(std::remove(recent.begin(), recent.end(), text), recent.end());
  recent.insert(recent.begin(), text);
  if (recent.size() > kRecentFiles) recent.resize(kRecentFiles);
}

fs::path default_settings_file() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return fs::path(xdg) / "lfg4d" / "viewer.json";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".config" / "lfg4d" / "viewer.json";
  return fs::path(".lfg4d-viewer.json");
}

ViewerSettings load_settings(const fs::path& file) {
  ViewerSettings s;
  if (!fs::exists(file)) return s;
  try {
    const json j = json::parse(read_text_file(file));
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    if (j.contains("layers")) s.layers = layers_from(j["layers"]);
    read_enum(j, "camera_mode", s.camera_mode, kCameraModeNames.size());
    if (const auto it = j.find("recent"); it != j.end() && it->is_array())
      for (const auto& r : *it)
        if (r.is_string() && s.recent.size() < kRecentFiles) s.recent.push_back(r.get<std::string>());
    if (j.contains("panels")) s.panels = panels_from(j["panels"]);
  } catch (const std::exception& e) {
    spdlog::warn("{}: viewer settings ignored ({}); using the defaults", file.string(), e.what());
    return ViewerSettings{};
  }
  return s;
}

void save_settings(const ViewerSettings& s, const fs::path& file) {
  if (file.has_parent_path()) ensure_writable_dir(file.parent_path());
  const json j = {{"layers", layers_json(s.layers)},
                  {"camera_mode", static_cast<int>(s.camera_mode)},
                  {"recent", s.recent},
                  {"panels", panels_json(s.panels)}};
  write_file_atomic(file, j.dump(1) + "\n");
}

}  // namespace lfg::ui
