#include "splat/splat_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"

namespace lfg::splat {
namespace fs = std::filesystem;
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, ".splat floats are written as in memory: little endian only");

namespace {

uint8_t to_byte(float value) { return static_cast<uint8_t>(std::lround(std::clamp(value, 0.0f, 255.0f))); }

void encode(const Gaussian& g, uint8_t* record) {
  const float position[3] = {g.position.x(), g.position.y(), g.position.z()};
  const float scale[3] = {g.scale.x(), g.scale.y(), g.scale.z()};
  std::memcpy(record, position, 12);
  std::memcpy(record + 12, scale, 12);
  for (int c = 0; c < 3; ++c) record[24 + c] = to_byte(g.color[c] * 255);
  record[27] = to_byte(g.opacity * 255);
  const Eigen::Quaternionf q = g.rotation.normalized();
  const float wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int c = 0; c < 4; ++c) record[28 + c] = to_byte(wxyz[c] * 128 + 128);
}

Gaussian decode(const uint8_t* record) {
  Gaussian g;
  float position[3], scale[3];
  std::memcpy(position, record, 12);
  std::memcpy(scale, record + 12, 12);
  g.position = {position[0], position[1], position[2]};
  g.scale = {scale[0], scale[1], scale[2]};
  for (int c = 0; c < 3; ++c) g.color[c] = record[24 + c] / 255.0f;
  g.opacity = record[27] / 255.0f;
  const Eigen::Quaternionf q((record[28] - 128) / 128.0f, (record[29] - 128) / 128.0f, (record[30] - 128) / 128.0f,
                             (record[31] - 128) / 128.0f);
  g.rotation = q.norm() > 0 ? q.normalized() : Eigen::Quaternionf::Identity();
  return g;
}

}  // namespace

float splat_importance(const Gaussian& g) { return g.scale.x() * g.scale.y() * g.scale.z() * g.opacity; }

void write_splat_file(const fs::path& path, const std::vector<Gaussian>& gaussians) {
  std::vector<float> importance(gaussians.size());
  for (size_t i = 0; i < gaussians.size(); ++i) importance[i] = splat_importance(gaussians[i]);
  std::vector<uint32_t> order(gaussians.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return importance[a] > importance[b]; });

  AtomicFile file(path);
  constexpr size_t kChunk = 65536;
  std::vector<uint8_t> buffer(kChunk * kSplatRecordBytes);
  for (size_t begin = 0; begin < order.size(); begin += kChunk) {
    const size_t end = std::min(order.size(), begin + kChunk);
    for (size_t i = begin; i < end; ++i) encode(gaussians[order[i]], &buffer[(i - begin) * kSplatRecordBytes]);
    file.stream().write(reinterpret_cast<const char*>(buffer.data()),
                        static_cast<std::streamsize>((end - begin) * kSplatRecordBytes));
  }
  file.commit();
}

std::vector<Gaussian> read_splat_file(const fs::path& path) {
  const std::string name = path.string();
  const std::vector<uint8_t> data = read_file_bytes(path);
  const size_t bytes = data.size();
  if (bytes >= 4 && std::memcmp(data.data(), "ply\n", 4) == 0)
    throw file_error(name, "this is a PLY file, not a .splat (read it as a 3DGS PLY)");
  if (bytes % kSplatRecordBytes != 0)
    throw file_error(name, "not a .splat file: " + std::to_string(bytes) + " bytes is no multiple of 32");
  std::vector<Gaussian> out(bytes / kSplatRecordBytes);
  for (size_t i = 0; i < out.size(); ++i) out[i] = decode(&data[i * kSplatRecordBytes]);
  return out;
}

}  // namespace lfg::splat
