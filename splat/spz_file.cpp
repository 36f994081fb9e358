#include "splat/spz_file.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kMagic = 0x5053474e;  // "NGSP"
constexpr uint32_t kVersion = 3;
constexpr size_t kHeaderBytes = 16;
constexpr float kColorScale = 0.15f;  // SPZ's SH DC quantisation scale (not the SH constant)
constexpr int kMaxPositionBits = 23;  // 24-bit signed

uint8_t to_byte(float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f))); }

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint32_t get_u32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24); }

// The most fractional bits with every |coordinate| * 2^bits below 2^23.
int fractional_bits(const std::vector<Gaussian>& gaussians, const std::string& where) {
  float largest = 0;
  for (const Gaussian& g : gaussians) {
    if (!g.position.allFinite()) throw file_error(where, "a splat centre is not finite; SPZ stores fixed point");
    largest = std::max(largest, g.position.cwiseAbs().maxCoeff());
  }
  int bits = kMaxPositionBits;
  while (bits > 0 && std::ldexp(static_cast<double>(largest), bits) >= (1 << kMaxPositionBits) - 1) --bits;
  if (std::ldexp(static_cast<double>(largest), bits) >= (1 << kMaxPositionBits) - 1)
    throw file_error(where, "a splat centre is beyond SPZ's 24-bit range (|coordinate| >= 8388607)");
  return bits;
}

// Smallest three: the largest |component| is dropped (its sign made positive), the others kept as a
// sign bit and 9 bits of |c| / sqrt(1/2), first component in the highest bits, as SPZ v3 packs them.
uint32_t pack_rotation(const Eigen::Quaternionf& rotation) {
  const Eigen::Quaternionf q = rotation.normalized();
  const float xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
  int largest = 0;
  for (int i = 1; i < 4; ++i)
    if (std::abs(xyzw[i]) > std::abs(xyzw[largest])) largest = i;
  const bool negate = xyzw[largest] < 0;
  constexpr float kMask = 511;
  uint32_t packed = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    const uint32_t negative = (xyzw[i] < 0) != negate ? 1u : 0u;
    const uint32_t magnitude =
        static_cast<uint32_t>(std::lround(std::min(kMask, kMask * std::abs(xyzw[i]) / static_cast<float>(M_SQRT1_2))));
    packed = (packed << 10) | (negative << 9) | magnitude;
  }
  return packed | (static_cast<uint32_t>(largest) << 30);
}

Eigen::Quaternionf unpack_rotation(uint32_t packed) {
  float xyzw[4] = {0, 0, 0, 0};
  const int largest = static_cast<int>(packed >> 30);
  float sum = 0;
  for (int i = 3; i >= 0; --i) {
    if (i == largest) continue;
    const float magnitude = static_cast<float>(packed & 511u) / 511.0f * static_cast<float>(M_SQRT1_2);
    xyzw[i] = (packed >> 9) & 1u ? -magnitude : magnitude;
    sum += xyzw[i] * xyzw[i];
    packed >>= 10;
  }
  xyzw[largest] = std::sqrt(std::max(0.0f, 1 - sum));
  return Eigen::Quaternionf(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).normalized();
}

std::string gzip(const std::string& data, const std::string& where) {
  z_stream zs{};
  // windowBits 15 + 16: a gzip header and trailer, as SPZ readers expect.
  if (deflateInit2(&zs, Z_BEST_COMPRESSION, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    throw file_error(where, "cannot start gzip compression");
  std::string out(deflateBound(&zs, data.size()), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw file_error(where, "gzip compression failed");
  return out;
}

// Bytes the stream should inflate to, from its header (version, count, SH degree); 0 for a header
// that is not SPZ's.
uint64_t expected_bytes(const uint8_t* header) {
  const uint32_t version = get_u32(&header[4]), n = get_u32(&header[8]);
  const int sh_degree = header[12];
  if (get_u32(header) != kMagic || version < 2 || version > 3 || sh_degree > 4) return 0;
  const uint64_t sh = static_cast<uint64_t>(3 * ((sh_degree + 1) * (sh_degree + 1) - 1));
  return kHeaderBytes + static_cast<uint64_t>(n) * (9 + 1 + 3 + 3 + (version == 2 ? 3 : 4) + sh);
}

// Inflates a gzip stream, no further than its header says it holds (a hostile stream cannot make it
// allocate more than that and one chunk).
std::vector<uint8_t> gunzip(const std::vector<uint8_t>& in, const std::string& where) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) throw file_error(where, "cannot start gzip decompression");
  std::vector<uint8_t> out, chunk(1u << 20);
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = static_cast<uInt>(in.size());
  uint64_t limit = 0;  // known once the header is out
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = chunk.data();
    zs.avail_out = static_cast<uInt>(chunk.size());
    rc = inflate(&zs, Z_NO_FLUSH);
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(chunk.size() - zs.avail_out));
    if (limit == 0 && out.size() >= kHeaderBytes) limit = expected_bytes(out.data());
    if (out.size() >= kHeaderBytes && out.size() > limit) break;  // not SPZ's header, or more than it says
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END && out.size() >= kHeaderBytes && limit == 0)
    throw file_error(where, "not an SPZ file (no NGSP header of version 2 or 3)");
  if (rc != Z_STREAM_END) throw file_error(where, "not an SPZ file: its gzip stream is corrupt, truncated or too long");
  return out;
}

}  // namespace

void write_spz(const fs::path& path, const std::vector<Gaussian>& gaussians) {
  const std::string where = path.string();
  const size_t n = gaussians.size();
  const int bits = fractional_bits(gaussians, where);
  std::string raw;
  raw.reserve(kHeaderBytes + n * 20);
  put_u32(raw, kMagic);
  put_u32(raw, kVersion);
  put_u32(raw, static_cast<uint32_t>(n));
  raw.push_back(0);                        // SH degree: no higher bands
  raw.push_back(static_cast<char>(bits));  // fractional bits of the positions
  raw.push_back(0);                        // flags: not trained with antialiasing
  raw.push_back(0);                        // reserved
  const double unit = std::ldexp(1.0, bits);
  for (const Gaussian& g : gaussians)
    for (int a = 0; a < 3; ++a) {
      const int32_t fixed = static_cast<int32_t>(std::lround(g.position[a] * unit));
      for (int b = 0; b < 3; ++b) raw.push_back(static_cast<char>((fixed >> (8 * b)) & 0xff));
    }
  for (const Gaussian& g : gaussians) raw.push_back(static_cast<char>(to_byte(g.opacity * 255)));
  for (const Gaussian& g : gaussians)
    for (int c = 0; c < 3; ++c) {
      const float dc = (g.color[c] - 0.5f) / kShC0;
      raw.push_back(static_cast<char>(to_byte((dc * kColorScale + 0.5f) * 255)));
    }
  for (const Gaussian& g : gaussians)
    for (int a = 0; a < 3; ++a)
      raw.push_back(static_cast<char>(to_byte((std::log(std::max(g.scale[a], 1e-30f)) + 10) * 16)));
  for (const Gaussian& g : gaussians) put_u32(raw, pack_rotation(g.rotation));
  write_file_atomic(path, gzip(raw, where));
}

std::vector<Gaussian> read_spz(const fs::path& path) {
  const std::string where = path.string();
  const std::vector<uint8_t> file = read_file_bytes(path);
  if (file.size() >= 4 && get_u32(file.data()) == kMagic)
    throw file_error(where, "SPZ version 4 (zstd) is not supported; write version 3 (gzip)");
  if (file.size() < 2 || file[0] != 0x1f || file[1] != 0x8b) throw file_error(where, "not an SPZ file (no gzip stream)");
  if (file.size() > UINT32_MAX) throw file_error(where, "SPZ file over 4 GB (zlib takes its input in 32-bit lengths here)");
  const std::vector<uint8_t> raw = gunzip(file, where);
  if (raw.size() < kHeaderBytes || get_u32(raw.data()) != kMagic) throw file_error(where, "not an SPZ file (no NGSP header)");
  const uint32_t version = get_u32(&raw[4]), n = get_u32(&raw[8]);
  const int sh_degree = raw[12], bits = raw[13];
  if (version < 2 || version > 3) throw file_error(where, "SPZ version " + std::to_string(version) + " is not supported (2 or 3)");
  if (sh_degree > 4 || bits > 24) throw file_error(where, "not an SPZ file (SH degree or fractional bits out of range)");
  const uint64_t needed = expected_bytes(raw.data());
  if (raw.size() != needed)
    throw file_error(where, "SPZ file holds " + std::to_string(raw.size()) + " bytes where " + std::to_string(n) +
                                " splats take " + std::to_string(needed));
  const uint8_t* positions = &raw[kHeaderBytes];
  const uint8_t* alphas = positions + 9ull * n;
  const uint8_t* colors = alphas + n;
  const uint8_t* scales = colors + 3ull * n;
  const uint8_t* rotations = scales + 3ull * n;
  const double unit = std::ldexp(1.0, -bits);
  std::vector<Gaussian> out(n);
  for (size_t i = 0; i < n; ++i) {
    Gaussian& g = out[i];
    for (int a = 0; a < 3; ++a) {
      const uint8_t* p = positions + 9 * i + 3 * a;
      int32_t fixed = p[0] | (p[1] << 8) | (p[2] << 16);
      if (fixed & 0x800000) fixed -= 1 << 24;  // sign of the 24-bit value
      g.position[a] = static_cast<float>(fixed * unit);
      g.color[a] = ((colors[3 * i + a] / 255.0f - 0.5f) / kColorScale) * kShC0 + 0.5f;
      g.scale[a] = std::exp(scales[3 * i + a] / 16.0f - 10);
    }
    g.opacity = alphas[i] / 255.0f;
    if (version == 2) {
      const uint8_t* r = rotations + 3 * i;
      const Eigen::Vector3f xyz(r[0] / 127.5f - 1, r[1] / 127.5f - 1, r[2] / 127.5f - 1);
      g.rotation = Eigen::Quaternionf(std::sqrt(std::max(0.0f, 1 - xyz.squaredNorm())), xyz.x(), xyz.y(), xyz.z());
    } else {
      g.rotation = unpack_rotation(get_u32(rotations + 4 * i));
    }
  }
  return out;
}

}  // namespace lfg::splat
