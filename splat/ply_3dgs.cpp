#include "splat/ply_3dgs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"
#include "splat/ply_header.h"

namespace lfg::splat {
namespace fs = std::filesystem;
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "PLY data is written as in memory: little endian only");

namespace {

constexpr size_t kChunk = 16384;  // Gaussians converted per write/read call
constexpr float kMinOpacity = 1e-6f, kMinScale = 1e-30f;

void check_degree(int degree) {
  if (degree < 0 || degree > 3) throw Error("3DGS PLY: SH degree must be 0..3, not " + std::to_string(degree));
}

float logit(float p) {
  p = std::clamp(p, kMinOpacity, 1 - kMinOpacity);
  return std::log(p / (1 - p));
}

float sigmoid(float x) { return 1 / (1 + std::exp(-x)); }

}  // namespace

std::string inria_ply_header(size_t count, int sh_degree) {
  check_degree(sh_degree);
  std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(count) + "\n";
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"})
    h += std::string("property float ") + name + "\n";
  for (int i = 0; i < sh_rest_per_gaussian(sh_degree); ++i) h += "property float f_rest_" + std::to_string(i) + "\n";
  for (const char* name : {"opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    h += std::string("property float ") + name + "\n";
  return h + "end_header\n";
}

uint64_t ply_3dgs_bytes(size_t count, int sh_degree) {
  const uint64_t floats = 17 + static_cast<uint64_t>(sh_rest_per_gaussian(sh_degree));
  return inria_ply_header(count, sh_degree).size() + count * floats * sizeof(float);
}

void write_3dgs_ply(const fs::path& path, const std::vector<Gaussian>& gaussians, int sh_degree,
                    const std::vector<float>* sh_rest) {
  check_degree(sh_degree);
  const size_t rest = static_cast<size_t>(sh_rest_per_gaussian(sh_degree));
  if (sh_rest && sh_rest->size() != gaussians.size() * rest)
    throw file_error(path.string(), "SH coefficients do not match the Gaussians (" + std::to_string(sh_rest->size()) +
                                        " values for " + std::to_string(gaussians.size()) + " splats of degree " +
                                        std::to_string(sh_degree) + ")");
  const size_t floats = 17 + rest;  // position, normal, DC colour, rest, opacity, scale, rotation
  AtomicFile file(path);
  const std::string header = inria_ply_header(gaussians.size(), sh_degree);
  file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  std::vector<float> buffer(kChunk * floats, 0.0f);  // normals and absent SH bands stay 0
  for (size_t begin = 0; begin < gaussians.size(); begin += kChunk) {
    const size_t end = std::min(gaussians.size(), begin + kChunk);
    for (size_t i = begin; i < end; ++i) {
      const Gaussian& g = gaussians[i];
      float* v = &buffer[(i - begin) * floats];
      v[0] = g.position.x(), v[1] = g.position.y(), v[2] = g.position.z();
      for (int c = 0; c < 3; ++c) v[6 + c] = (g.color[c] - 0.5f) / kShC0;
      if (sh_rest && rest > 0) std::memcpy(v + 9, &(*sh_rest)[i * rest], rest * sizeof(float));
      float* tail = v + 9 + rest;
      tail[0] = logit(g.opacity);
      for (int a = 0; a < 3; ++a) tail[1 + a] = std::log(std::max(g.scale[a], kMinScale));
      tail[4] = g.rotation.w(), tail[5] = g.rotation.x(), tail[6] = g.rotation.y(), tail[7] = g.rotation.z();
    }
    file.stream().write(reinterpret_cast<const char*>(buffer.data()),
                        static_cast<std::streamsize>((end - begin) * floats * sizeof(float)));
  }
  file.commit();
}

Ply3dgs read_3dgs_ply(const fs::path& path) {
  const std::string name = path.string();
  const uint64_t file_bytes = regular_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(name, "cannot open for reading");
  const PlyHeader header = read_ply_header(in, name);
  if (header.format != "binary_little_endian")
    throw file_error(name, "3DGS PLY must be binary_little_endian, found " + header.format);
  if (header.elements.empty() || header.elements.front().name != "vertex")
    throw file_error(name, "3DGS PLY must start with the vertex element");
  const PlyElement& vertex = header.elements.front();

  std::map<std::string, size_t> column;  // property name -> float index within a record
  std::map<int, size_t> rest_column;     // f_rest index -> float index
  for (size_t i = 0; i < vertex.properties.size(); ++i) {
    const PlyProperty& p = vertex.properties[i];
    if (p.type != "float" && p.type != "float32")
      throw file_error(name, "property '" + printable_excerpt(p.name) + "' is " + printable_excerpt(p.type) +
                                 "; a 3DGS PLY has only float properties");
    column[p.name] = i;
    if (p.name.rfind("f_rest_", 0) == 0) {
      const std::string digits = p.name.substr(7);
      if (digits.empty() || digits.size() > 3 || digits.find_first_not_of("0123456789") != std::string::npos)
        throw file_error(name, "property '" + printable_excerpt(p.name) + "' is no numbered f_rest_ coefficient");
      rest_column[std::stoi(digits)] = i;
    }
  }
  auto need = [&](const std::string& property) {
    const auto it = column.find(property);
    if (it == column.end()) throw file_error(name, "not a 3DGS PLY: property '" + property + "' is missing");
    return it->second;
  };
  const size_t x = need("x"), y = need("y"), z = need("z"), opacity = need("opacity");
  const size_t dc[3] = {need("f_dc_0"), need("f_dc_1"), need("f_dc_2")};
  const size_t scale[3] = {need("scale_0"), need("scale_1"), need("scale_2")};
  const size_t rot[4] = {need("rot_0"), need("rot_1"), need("rot_2"), need("rot_3")};

  Ply3dgs out;
  const size_t rest = rest_column.size();
  while (out.sh.degree < 3 && static_cast<size_t>(sh_rest_per_gaussian(out.sh.degree)) < rest) ++out.sh.degree;
  if (static_cast<size_t>(sh_rest_per_gaussian(out.sh.degree)) != rest ||
      (rest > 0 && (rest_column.begin()->first != 0 || rest_column.rbegin()->first != static_cast<int>(rest) - 1)))
    throw file_error(name, std::to_string(rest) + " f_rest properties fit no SH degree (expected 0, 9, 24 or 45, numbered from 0)");
  std::vector<size_t> rest_order;
  for (const auto& [index, col] : rest_column) rest_order.push_back(col);

  const size_t floats = vertex.properties.size(), n = vertex.count;
  const size_t record_bytes = floats * sizeof(float);
  // A division on the bytes after the header (the header cannot be longer than the file it was read
  // from): a corrupt count can neither overflow nor allocate more than the file holds.
  if (header.header_bytes > file_bytes || n > (file_bytes - header.header_bytes) / record_bytes)
    throw file_error(name, "truncated: header announces " + std::to_string(n) + " splats of " +
                               std::to_string(record_bytes) + " bytes but the file has " + std::to_string(file_bytes) +
                               " bytes");
  in.seekg(static_cast<std::streamoff>(header.header_bytes));

  out.gaussians.resize(n);
  out.sh.coefficients.resize(n * rest);
  std::vector<float> buffer(kChunk * floats);
  for (size_t begin = 0; begin < n; begin += kChunk) {
    const size_t end = std::min(n, begin + kChunk);
    if (!in.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>((end - begin) * record_bytes)))
      throw file_error(name, "read error in the splat data");
    for (size_t i = begin; i < end; ++i) {
      const float* v = &buffer[(i - begin) * floats];
      Gaussian& g = out.gaussians[i];
      g.position = {v[x], v[y], v[z]};
      for (int c = 0; c < 3; ++c) g.color[c] = 0.5f + kShC0 * v[dc[c]];
      for (size_t j = 0; j < rest; ++j) out.sh.coefficients[i * rest + j] = v[rest_order[j]];
      g.opacity = sigmoid(v[opacity]);
      for (int a = 0; a < 3; ++a) g.scale[a] = std::exp(v[scale[a]]);
      g.rotation = Eigen::Quaternionf(v[rot[0]], v[rot[1]], v[rot[2]], v[rot[3]]);
      const float norm = g.rotation.norm();
      g.rotation = norm > 0 ? Eigen::Quaternionf(g.rotation.coeffs() / norm) : Eigen::Quaternionf::Identity();
    }
  }
  return out;
}

}  // namespace lfg::splat
