#include "splat/gltf_splats.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kGlbMagic = 0x46546c67, kJsonChunk = 0x4e4f534a, kBinChunk = 0x004e4942;
constexpr int kFloat = 5126, kUnsignedByte = 5121, kArrayBuffer = 34962;
const char* const kRotation = "KHR_gaussian_splatting:ROTATION";
const char* const kScale = "KHR_gaussian_splatting:SCALE";
const char* const kOpacity = "KHR_gaussian_splatting:OPACITY";
const char* const kShDc = "KHR_gaussian_splatting:SH_DEGREE_0_COEF_0";

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint32_t get_u32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24); }

struct Attribute {
  const char* name;
  const char* type;
  int component_type, components;
  bool normalized;
  std::string bytes;
};

template <class T>
void append(std::string& bytes, const T* values, size_t n) {
  bytes.append(reinterpret_cast<const char*>(values), n * sizeof(T));
}

}  // namespace

void write_gltf_splats(const fs::path& path, const std::vector<Gaussian>& gaussians) {
  const size_t n = gaussians.size();
  std::vector<Attribute> attributes = {{"POSITION", "VEC3", kFloat, 3, false, {}},
                                       {"COLOR_0", "VEC4", kUnsignedByte, 4, true, {}},
                                       {kRotation, "VEC4", kFloat, 4, false, {}},
                                       {kScale, "VEC3", kFloat, 3, false, {}},
                                       {kOpacity, "SCALAR", kFloat, 1, false, {}},
                                       {kShDc, "VEC3", kFloat, 3, false, {}}};
  for (Attribute& a : attributes) a.bytes.reserve(n * a.components * (a.component_type == kFloat ? 4 : 1));
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(n ? INFINITY : 0), hi = Eigen::Vector3f::Constant(n ? -INFINITY : 0);
  for (const Gaussian& original : gaussians) {
    const Gaussian g = transformed(original, opencv_to_right_up_back());
    const Eigen::Vector3f& p = g.position;
    if (!p.allFinite()) throw file_error(path.string(), "a splat centre is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    append(attributes[0].bytes, p.data(), 3);
    const auto byte = [](float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
    const uint8_t rgba[4] = {byte(g.color.x()), byte(g.color.y()), byte(g.color.z()), byte(g.opacity)};
    append(attributes[1].bytes, rgba, 4);
    const Eigen::Quaternionf& q = g.rotation;
    const float xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
    append(attributes[2].bytes, xyzw, 4);
    append(attributes[3].bytes, g.scale.data(), 3);
    append(attributes[4].bytes, &g.opacity, 1);
    const Eigen::Vector3f dc = (g.color - Eigen::Vector3f::Constant(0.5f)) / kShC0;
    append(attributes[5].bytes, dc.data(), 3);
  }
  nlohmann::json buffer_views = nlohmann::json::array(), accessors = nlohmann::json::array(),
                 names = nlohmann::json::object();
  std::string bin;
  for (size_t i = 0; i < attributes.size(); ++i) {
    const Attribute& a = attributes[i];
    buffer_views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", a.bytes.size()}, {"target", kArrayBuffer}});
    nlohmann::json accessor = {{"bufferView", i}, {"componentType", a.component_type}, {"count", n}, {"type", a.type}};
    if (a.normalized) accessor["normalized"] = true;
    if (i == 0) {
      accessor["min"] = {lo.x(), lo.y(), lo.z()};
      accessor["max"] = {hi.x(), hi.y(), hi.z()};
    }
    accessors.push_back(accessor);
    names[a.name] = i;
    bin += a.bytes;
    bin.append((4 - bin.size() % 4) % 4, '\0');  // every view starts 4-byte aligned
  }
  const nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "lfg4d"}}},
      {"extensionsUsed", {"KHR_gaussian_splatting"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "static splats"}}}},
      {"meshes",
       {{{"name", "static splats"},
         {"primitives",
          {{{"mode", 0},
            {"attributes", names},
            {"extensions",
             {{"KHR_gaussian_splatting", {{"kernel", "ellipse"}, {"colorSpace", "srgb_rec709_display"}}}}}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", buffer_views},
      {"accessors", accessors}};
  std::string json = gltf.dump();
  json.append((4 - json.size() % 4) % 4, ' ');  // the JSON chunk is padded with spaces
  std::string out;
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  put_u32(out, static_cast<uint32_t>(json.size()));
  put_u32(out, kJsonChunk);
  out += json;
  put_u32(out, static_cast<uint32_t>(bin.size()));
  put_u32(out, kBinChunk);
  out += bin;
  write_file_atomic(path, out);
}

std::vector<Gaussian> read_gltf_splats(const fs::path& path) {
  const std::string where = path.string();
  const std::vector<uint8_t> file = read_file_bytes(path);
  if (file.size() < 20 || get_u32(file.data()) != kGlbMagic) throw file_error(where, "not a binary glTF (GLB) file");
  const uint64_t json_size = get_u32(&file[12]);
  if (get_u32(&file[16]) != kJsonChunk || 20 + json_size + 8 > file.size())
    throw file_error(where, "GLB file without a JSON chunk and a BIN chunk");
  const uint64_t bin_at = 20 + json_size + 8, bin_size = get_u32(&file[20 + json_size]);
  if (get_u32(&file[20 + json_size + 4]) != kBinChunk || bin_size > file.size() - bin_at)
    throw file_error(where, "GLB file's BIN chunk is missing or truncated");
  try {
    const nlohmann::json gltf = nlohmann::json::parse(file.begin() + 20, file.begin() + 20 + static_cast<std::ptrdiff_t>(json_size));
    const nlohmann::json* primitive = nullptr;
    for (const auto& mesh : gltf.at("meshes"))
      for (const auto& p : mesh.at("primitives"))
        if (!primitive && p.contains("extensions") && p["extensions"].contains("KHR_gaussian_splatting")) primitive = &p;
    if (!primitive) throw file_error(where, "no KHR_gaussian_splatting primitive");
    // The floats of one attribute, tightly packed as written above.
    const auto floats = [&](const char* name, int components, size_t& count) {
      const auto& accessor = gltf.at("accessors").at(primitive->at("attributes").at(name).get<size_t>());
      const auto& view = gltf.at("bufferViews").at(accessor.at("bufferView").get<size_t>());
      count = accessor.at("count").get<size_t>();
      const uint64_t offset = view.value("byteOffset", 0ull) + accessor.value("byteOffset", 0ull);
      if (accessor.at("componentType").get<int>() != kFloat || view.value("byteStride", 0) != 0)
        throw file_error(where, std::string(name) + " is not tightly packed float");
      if (offset > bin_size || count > (bin_size - offset) / (4 * components))  // no product to overflow
        throw file_error(where, std::string(name) + " reaches past the BIN chunk");
      std::vector<float> out(count * components);
      std::memcpy(out.data(), &file[bin_at + offset], out.size() * 4);
      return out;
    };
    size_t n = 0, m = 0;
    const std::vector<float> position = floats("POSITION", 3, n);
    const auto same = [&](const char* name, int components) {
      std::vector<float> v = floats(name, components, m);
      if (m != n) throw file_error(where, std::string(name) + " has a count other than POSITION's");
      return v;
    };
    const std::vector<float> rotation = same(kRotation, 4), scale = same(kScale, 3), opacity = same(kOpacity, 1),
                             dc = same(kShDc, 3);
    std::vector<Gaussian> out(n);
    for (size_t i = 0; i < n; ++i) {
      Gaussian& g = out[i];
      g.position = {position[3 * i], position[3 * i + 1], position[3 * i + 2]};
      g.rotation = Eigen::Quaternionf(rotation[4 * i + 3], rotation[4 * i], rotation[4 * i + 1], rotation[4 * i + 2]);
      g.scale = {scale[3 * i], scale[3 * i + 1], scale[3 * i + 2]};
      g.opacity = opacity[i];
      g.color = Eigen::Vector3f(dc[3 * i], dc[3 * i + 1], dc[3 * i + 2]) * kShC0 + Eigen::Vector3f::Constant(0.5f);
      g = transformed(g, opencv_to_right_up_back());
    }
    return out;
  } catch (const nlohmann::json::exception&) {
    throw file_error(where, "not a KHR_gaussian_splatting glTF: its JSON is malformed or lacks an accessor the splats need");
  }
}

}  // namespace lfg::splat
