#include "splat/sog_file.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"
#include "recon/zip_archive.h"
#include "splat/morton_order.h"
#include "splat/webp_image.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

constexpr int kCodebookSize = 256;
constexpr int kLloydIterations = 16;  // the codebooks' error stops falling after about 10
const char* const kImages[] = {"means_l.webp", "means_u.webp", "quats.webp", "scales.webp", "sh0.webp"};

// SOG's companding of centres: fine steps near the origin (the camera), coarse far away.
float log_transform(float x) { return std::copysign(std::log(std::abs(x) + 1), x); }
float inverse_log_transform(float v) { return std::copysign(std::exp(std::abs(v)) - 1, v); }

uint8_t to_byte(float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f))); }

struct Layout {
  int width = 4, height = 4;
};
Layout layout_for(size_t n) {
  Layout l;
  l.width = std::max(4, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)) / 4) * 4));
  l.height = std::max(4, static_cast<int>(std::ceil(static_cast<double>(n) / l.width / 4) * 4));
  return l;
}

// Which quaternion component (w, x, y, z) goes where in a texel for each largest one, as SOG decodes.
constexpr int kKept[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

std::vector<float> floats(const nlohmann::json& j, size_t count, const std::string& what, const std::string& where) {
  if (!j.is_array() || j.size() < count || !std::all_of(j.begin(), j.end(), [](const auto& v) { return v.is_number(); }))
    throw file_error(where, "meta.json: " + what + " must hold " + std::to_string(count) + " numbers");
  return j.get<std::vector<float>>();
}

}  // namespace

Codebook quantize_256(const std::vector<float>& values) {
  Codebook out;
  out.labels.resize(values.size());
  std::vector<float> sorted(values);
  std::sort(sorted.begin(), sorted.end());
  std::vector<float> distinct(sorted);
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<float>& c = out.centroids;
  if (distinct.size() <= static_cast<size_t>(kCodebookSize)) {
    c = distinct;
  } else {
    // Lloyd's algorithm in 1D: each cluster is a run of the sorted values, between midpoints.
    std::vector<double> prefix(sorted.size() + 1, 0);
    for (size_t i = 0; i < sorted.size(); ++i) prefix[i + 1] = prefix[i] + sorted[i];
    c.resize(kCodebookSize);
    for (int k = 0; k < kCodebookSize; ++k) c[k] = sorted[static_cast<size_t>((k + 0.5) / kCodebookSize * sorted.size())];
    for (int it = 0; it < kLloydIterations; ++it) {
      size_t begin = 0;
      for (int k = 0; k < kCodebookSize; ++k) {
        const size_t end = k + 1 == kCodebookSize
                               ? sorted.size()
                               : static_cast<size_t>(std::upper_bound(sorted.begin(), sorted.end(), 0.5f * (c[k] + c[k + 1])) -
                                                     sorted.begin());
        if (end > begin) c[k] = static_cast<float>((prefix[end] - prefix[begin]) / static_cast<double>(end - begin));
        begin = std::max(begin, end);
      }
      std::sort(c.begin(), c.end());
    }
  }
  if (c.empty()) c.push_back(0);
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t above = static_cast<size_t>(std::lower_bound(c.begin(), c.end(), values[i]) - c.begin());
    size_t best = std::min(above, c.size() - 1);
    if (above > 0 && (above == c.size() || values[i] - c[above - 1] <= c[above] - values[i])) best = above - 1;
    out.labels[i] = static_cast<uint8_t>(best);
  }
  c.resize(kCodebookSize, c.back());  // readers index a full 256-entry table
  return out;
}

void write_sog(const fs::path& path, const std::vector<Gaussian>& gaussians, const std::vector<uint32_t>& order) {
  const std::string where = path.string();
  const size_t n = order.size();
  const Layout layout = layout_for(n);
  const size_t texels = static_cast<size_t>(layout.width) * layout.height;
  std::map<std::string, RgbaImage> images;
  for (const char* name : kImages) images[name] = {layout.width, layout.height, std::vector<uint8_t>(texels * 4, 0)};
  auto texel = [&](const char* image, size_t i) { return &images[image].rgba[4 * i]; };

  // Centres: 16 bits per axis between the companded bounds.
  float mins[3] = {0, 0, 0}, maxs[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    mins[a] = INFINITY;
    maxs[a] = -INFINITY;
    for (uint32_t g : order) {
      if (!std::isfinite(gaussians[g].position[a])) throw file_error(where, "a splat centre is not finite");
      mins[a] = std::min(mins[a], log_transform(gaussians[g].position[a]));
      maxs[a] = std::max(maxs[a], log_transform(gaussians[g].position[a]));
    }
    if (n == 0) mins[a] = maxs[a] = 0;
  }
  // Log scales and SH DC values of every axis / channel share one codebook each.
  std::vector<float> log_scales(3 * n), dc(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const Gaussian& g = gaussians[order[i]];
    for (int a = 0; a < 3; ++a) {
      const float range = maxs[a] - mins[a];
      const float q = range > 0 ? 65535 * (log_transform(g.position[a]) - mins[a]) / range : 0;
      const uint32_t v = static_cast<uint32_t>(std::lround(std::clamp(q, 0.0f, 65535.0f)));
      texel("means_l.webp", i)[a] = static_cast<uint8_t>(v & 0xff);
      texel("means_u.webp", i)[a] = static_cast<uint8_t>(v >> 8);
      log_scales[3 * i + a] = std::log(std::max(g.scale[a], 1e-30f));
      dc[3 * i + a] = (g.color[a] - 0.5f) / kShC0;
    }
    texel("means_l.webp", i)[3] = texel("means_u.webp", i)[3] = 255;
    // Smallest three, scaled by sqrt(2) into [-1, 1], the largest made positive.
    const Eigen::Quaternionf r = g.rotation.normalized();
    float q[4] = {r.w(), r.x(), r.y(), r.z()};
    int largest = 0;
    for (int k = 1; k < 4; ++k)
      if (std::abs(q[k]) > std::abs(q[largest])) largest = k;
    const float sign = q[largest] < 0 ? -1.0f : 1.0f;
    uint8_t* t = texel("quats.webp", i);
    for (int k = 0; k < 3; ++k) t[k] = to_byte(255 * (sign * q[kKept[largest][k]] * static_cast<float>(M_SQRT2) * 0.5f + 0.5f));
    t[3] = static_cast<uint8_t>(252 + largest);
    texel("sh0.webp", i)[3] = to_byte(g.opacity * 255);
  }
  const Codebook scales = quantize_256(log_scales), colors = quantize_256(dc);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      texel("scales.webp", i)[a] = scales.labels[3 * i + a];
      texel("sh0.webp", i)[a] = colors.labels[3 * i + a];
    }
  for (size_t i = 0; i < n; ++i) texel("scales.webp", i)[3] = 255;

  nlohmann::json meta = {
      {"version", 2},
      {"asset", {{"generator", "lfg4d"}}},
      {"count", n},
      {"means", {{"mins", mins}, {"maxs", maxs}, {"files", {"means_l.webp", "means_u.webp"}}}},
      {"scales", {{"codebook", scales.centroids}, {"files", {"scales.webp"}}}},
      {"quats", {{"files", {"quats.webp"}}}},
      {"sh0", {{"codebook", colors.centroids}, {"files", {"sh0.webp"}}}}};
  const std::string meta_text = meta.dump();
  const bool folder = path.filename() == "meta.json";
  if (folder) {
    ensure_writable_dir(path.parent_path().empty() ? fs::path(".") : path.parent_path());
    for (const auto& [name, image] : images)
      write_file_atomic(path.parent_path() / name, encode_webp_lossless(image, (path.parent_path() / name).string()));
    write_file_atomic(path, meta_text);  // last: a reader finds meta.json only with its images complete
    return;
  }
  AtomicFile file(path);
  ZipWriter zip(file.stream());
  zip.add("meta.json", meta_text.data(), meta_text.size());
  for (const auto& [name, image] : images) {
    const std::string webp = encode_webp_lossless(image, where + ": " + name);
    zip.add(name, webp.data(), webp.size());
  }
  zip.finish();
  file.commit();
}

void write_sog(const fs::path& path, const std::vector<Gaussian>& gaussians) {
  std::vector<uint32_t> order(gaussians.size());
  std::iota(order.begin(), order.end(), 0u);
  sort_morton(order, gaussians);
  write_sog(path, gaussians, order);
}

std::vector<Gaussian> read_sog(const fs::path& path) {
  const std::string where = path.string();
  std::map<std::string, std::vector<uint8_t>> files;
  std::string meta_text;
  if (path.filename() == "meta.json") {
    meta_text = read_text_file(path);
  } else {
    read_zip(path, "a .sog file", [&](const std::string& name, std::vector<uint8_t>&& bytes) { files[name] = std::move(bytes); });
    if (!files.count("meta.json")) throw file_error(where, "not a .sog file (no meta.json in it)");
    meta_text.assign(files["meta.json"].begin(), files["meta.json"].end());
  }
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(meta_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw file_error(where, "meta.json is not JSON (at byte " + std::to_string(e.byte) + ")");
  }
  if (!meta.is_object() || !meta.contains("version") || meta["version"] != 2) throw file_error(where, "only SOG version 2 is supported");
  const auto image = [&](const char* group, size_t k) {
    const nlohmann::json* files_of = meta.contains(group) && meta[group].is_object() && meta[group].contains("files")
                                         ? &meta[group]["files"] : nullptr;
    if (!files_of || !files_of->is_array() || files_of->size() <= k || !(*files_of)[k].is_string())
      throw file_error(where, std::string("meta.json names no image for ") + group);
    const std::string name = (*files_of)[k].get<std::string>();
    if (!files.empty()) {
      const auto it = files.find(name);
      if (it == files.end()) throw file_error(where, "the .sog file lacks " + printable_excerpt(name));
      return decode_webp(it->second.data(), it->second.size(), where + ": " + name);
    }
    const fs::path file = path.parent_path() / fs::path(name).filename();
    const std::vector<uint8_t> bytes = read_file_bytes(file);
    return decode_webp(bytes.data(), bytes.size(), file.string());
  };
  // meta.json's GROUP.KEY, named in our words when absent or of the wrong type.
  const auto field = [&](const char* group, const char* key) -> const nlohmann::json& {
    if (!meta.contains(group) || !meta[group].is_object() || !meta[group].contains(key))
      throw file_error(where, std::string("meta.json lacks ") + group + "." + key);
    return meta[group][key];
  };
  if (!meta.contains("count") || !meta["count"].is_number_unsigned()) throw file_error(where, "meta.json lacks a count");
  const size_t n = meta["count"].get<size_t>();
  const std::vector<float> mins = floats(field("means", "mins"), 3, "means.mins", where),
                           maxs = floats(field("means", "maxs"), 3, "means.maxs", where),
                           scale_book = floats(field("scales", "codebook"), kCodebookSize, "scales.codebook", where),
                           color_book = floats(field("sh0", "codebook"), kCodebookSize, "sh0.codebook", where);
  const RgbaImage lo = image("means", 0), hi = image("means", 1), quats = image("quats", 0), scales = image("scales", 0),
                  sh0 = image("sh0", 0);
  for (const RgbaImage* im : {&lo, &hi, &quats, &scales, &sh0})
    if (static_cast<size_t>(im->width) * im->height < n) throw file_error(where, "an image has fewer texels than count");
  std::vector<Gaussian> out(n);
  for (size_t i = 0; i < n; ++i) {
    Gaussian& g = out[i];
    const uint8_t* l = &lo.rgba[4 * i];
    const uint8_t* h = &hi.rgba[4 * i];
    for (int a = 0; a < 3; ++a) {
      const float v = static_cast<float>(l[a] | (h[a] << 8)) / 65535.0f;
      g.position[a] = inverse_log_transform(mins[a] + (maxs[a] - mins[a]) * v);
      g.scale[a] = std::exp(scale_book[scales.rgba[4 * i + a]]);
      g.color[a] = color_book[sh0.rgba[4 * i + a]] * kShC0 + 0.5f;
    }
    g.opacity = sh0.rgba[4 * i + 3] / 255.0f;
    const uint8_t* t = &quats.rgba[4 * i];
    if (t[3] < 252) throw file_error(where, "quats.webp: texel " + std::to_string(i) + " is no packed quaternion");
    const int largest = t[3] - 252;
    float q[4] = {0, 0, 0, 0}, sum = 0;
    for (int k = 0; k < 3; ++k) {
      q[kKept[largest][k]] = (t[k] / 255.0f * 2 - 1) / static_cast<float>(M_SQRT2);
      sum += q[kKept[largest][k]] * q[kKept[largest][k]];
    }
    q[largest] = std::sqrt(std::max(0.0f, 1 - sum));
    g.rotation = Eigen::Quaternionf(q[0], q[1], q[2], q[3]).normalized();
  }
  return out;
}

}  // namespace lfg::splat
