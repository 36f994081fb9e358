#include "recon/npz.h"

#include <zlib.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "recon/atomic_file.h"

namespace lfg {
namespace {

size_t dtype_size(const std::string& dtype, const std::string& where) {
  if (dtype.size() < 3) throw file_error(where, "unsupported dtype '" + dtype + "'");
  if (dtype[0] == '>') throw file_error(where, "big-endian dtype '" + dtype + "' is not supported");
  const char kind = dtype[1];
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw file_error(where, "unsupported dtype '" + dtype + "'");
  return std::stoul(dtype.substr(2));
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  return s + ")";
}

NpyArray parse_npy(const uint8_t* bytes, size_t size, const std::string& where) {
  static const char magic[] = "\x93NUMPY";
  if (size < 10 || std::memcmp(bytes, magic, 6) != 0) throw file_error(where, "not a .npy array");
  const int major = bytes[6];
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = bytes[8] | (bytes[9] << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (size < 12) throw file_error(where, "truncated .npy header");
    header_len = bytes[8] | (bytes[9] << 8) | (bytes[10] << 16) | (size_t(bytes[11]) << 24);
    offset = 12;
  } else {
    throw file_error(where, "unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > size) throw file_error(where, "truncated .npy header");
  const std::string header(reinterpret_cast<const char*>(bytes + offset), header_len);
  std::smatch m;
  NpyArray a;
  if (!std::regex_search(header, m, std::regex("'descr':\\s*'([^']+)'")))
    throw file_error(where, "npy header has no dtype");
  a.dtype = m[1];
  if (std::regex_search(header, m, std::regex("'fortran_order':\\s*True")))
    throw file_error(where, "Fortran-order arrays are not supported");
  if (!std::regex_search(header, m, std::regex("'shape':\\s*\\(([^)]*)\\)")))
    throw file_error(where, "npy header has no shape");
  std::stringstream dims(m[1].str());
  std::string dim;
  while (std::getline(dims, dim, ',')) {
    if (dim.find_first_not_of(" ") == std::string::npos) continue;
    a.shape.push_back(std::stoll(dim));
  }
  const size_t bytes_needed = static_cast<size_t>(a.count()) * dtype_size(a.dtype, where);
  const size_t data_at = offset + header_len;
  if (size - data_at < bytes_needed)
    throw file_error(where, "array data is truncated (" + std::to_string(size - data_at) + " of " +
                                std::to_string(bytes_needed) + " bytes)");
  a.data.assign(bytes + data_at, bytes + data_at + bytes_needed);
  return a;
}

std::vector<uint8_t> read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path.string(), "cannot open file");
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

uint64_t le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void put(std::string& s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace

int64_t NpyArray::count() const {
  int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

size_t NpyArray::item_size() const { return dtype_size(dtype, "array"); }

template <class T>
std::vector<T> NpyArray::values() const {
  const int64_t n = count();
  std::vector<T> out(static_cast<size_t>(n));
  auto convert = [&](auto tag) {
    using S = decltype(tag);
    const S* src = reinterpret_cast<const S*>(data.data());
    for (int64_t i = 0; i < n; ++i) out[i] = static_cast<T>(src[i]);
  };
  if (dtype == "<f4") convert(float{});
  else if (dtype == "<f8") convert(double{});
  else if (dtype == "<i4") convert(int32_t{});
  else if (dtype == "<i8") convert(int64_t{});
  else if (dtype == "|u1" || dtype == "|b1") convert(uint8_t{});
  else if (dtype == "<u2") convert(uint16_t{});
  else if (dtype == "<i2") convert(int16_t{});
  else throw Error("cannot convert dtype '" + dtype + "'");
  return out;
}
template std::vector<float> NpyArray::values<float>() const;
template std::vector<double> NpyArray::values<double>() const;
template std::vector<int32_t> NpyArray::values<int32_t>() const;
template std::vector<int64_t> NpyArray::values<int64_t>() const;
template std::vector<uint8_t> NpyArray::values<uint8_t>() const;
template std::vector<uint16_t> NpyArray::values<uint16_t>() const;

NpyArray read_npy(const std::filesystem::path& path) {
  const auto bytes = read_all(path);
  return parse_npy(bytes.data(), bytes.size(), path.string());
}

std::string npy_bytes(const NpyArray& a) {
  std::string dict = "{'descr': '" + a.dtype + "', 'fortran_order': False, 'shape': " + shape_text(a.shape) + ", }";
  // 10 fixed bytes + header, padded with spaces and a final newline to a multiple of 64.
  size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  put(out, dict.size(), 2);
  out += dict;
  out.append(reinterpret_cast<const char*>(a.data.data()), a.data.size());
  return out;
}

NpzArchive read_npz(const std::filesystem::path& path) {
  const auto bytes = read_all(path);
  const std::string where = path.string();
  // Find the end-of-central-directory record (and its ZIP64 form when present).
  if (bytes.size() < 22) throw file_error(where, "not an .npz archive (too short)");
  int64_t eocd = -1;
  for (int64_t i = static_cast<int64_t>(bytes.size()) - 22; i >= 0 && i >= static_cast<int64_t>(bytes.size()) - 65557; --i)
    if (le(&bytes[i], 4) == 0x06054b50) { eocd = i; break; }
  if (eocd < 0) throw file_error(where, "not an .npz archive (no ZIP directory)");
  uint64_t entries = le(&bytes[eocd + 10], 2), cd_offset = le(&bytes[eocd + 16], 4);
  if (cd_offset == 0xffffffff || entries == 0xffff) {
    const int64_t loc = eocd - 20;
    if (loc < 0 || le(&bytes[loc], 4) != 0x07064b50) throw file_error(where, "broken ZIP64 directory");
    const uint64_t z64 = le(&bytes[loc + 8], 8);
    if (z64 + 56 > bytes.size() || le(&bytes[z64], 4) != 0x06064b50) throw file_error(where, "broken ZIP64 directory");
    entries = le(&bytes[z64 + 32], 8);
    cd_offset = le(&bytes[z64 + 48], 8);
  }
  NpzArchive out;
  uint64_t p = cd_offset;
  for (uint64_t e = 0; e < entries; ++e) {
    if (p + 46 > bytes.size() || le(&bytes[p], 4) != 0x02014b50) throw file_error(where, "corrupt ZIP directory");
    const int method = static_cast<int>(le(&bytes[p + 10], 2));
    uint64_t csize = le(&bytes[p + 20], 4), usize = le(&bytes[p + 24], 4);
    const size_t name_len = le(&bytes[p + 28], 2), extra_len = le(&bytes[p + 30], 2), comment_len = le(&bytes[p + 32], 2);
    uint64_t local = le(&bytes[p + 42], 4);
    if (p + 46 + name_len + extra_len > bytes.size()) throw file_error(where, "corrupt ZIP directory");
    std::string name(reinterpret_cast<const char*>(&bytes[p + 46]), name_len);
    // ZIP64 extra field: the 0xffffffff fields follow in order usize, csize, local offset.
    for (size_t x = p + 46 + name_len; x + 4 <= p + 46 + name_len + extra_len;) {
      const uint64_t id = le(&bytes[x], 2), len = le(&bytes[x + 2], 2);
      if (id == 0x0001) {
        size_t f = x + 4;
        if (usize == 0xffffffff) { usize = le(&bytes[f], 8); f += 8; }
        if (csize == 0xffffffff) { csize = le(&bytes[f], 8); f += 8; }
        if (local == 0xffffffff) { local = le(&bytes[f], 8); }
      }
      x += 4 + len;
    }
    p += 46 + name_len + extra_len + comment_len;
    if (local + 30 > bytes.size() || le(&bytes[local], 4) != 0x04034b50) throw file_error(where, "corrupt ZIP member " + name);
    const uint64_t data_at = local + 30 + le(&bytes[local + 26], 2) + le(&bytes[local + 28], 2);
    if (data_at + csize > bytes.size()) throw file_error(where, "ZIP member " + name + " is truncated");
    std::vector<uint8_t> raw;
    if (method == 0) {
      raw.assign(bytes.begin() + data_at, bytes.begin() + data_at + csize);
    } else if (method == 8) {
      raw.resize(usize);
      z_stream zs{};
      zs.next_in = const_cast<Bytef*>(&bytes[data_at]);
      zs.avail_in = static_cast<uInt>(csize);
      zs.next_out = raw.data();
      zs.avail_out = static_cast<uInt>(usize);
      if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw file_error(where, "zlib failure");
      const int rc = inflate(&zs, Z_FINISH);
      inflateEnd(&zs);
      if (rc != Z_STREAM_END) throw file_error(where, "cannot inflate ZIP member " + name);
    } else {
      throw file_error(where, "ZIP member " + name + " uses unsupported compression " + std::to_string(method));
    }
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    out[name] = parse_npy(raw.data(), raw.size(), where + ":" + name);
  }
  return out;
}

void NpzWriter::add(const std::string& name, NpyArray array) {
  for (auto& [n, a] : arrays_)
    if (n == name) { a = std::move(array); return; }
  arrays_.emplace_back(name, std::move(array));
}

void NpzWriter::add_string(const std::string& name, const std::string& text) {
  add(name, {static_cast<int64_t>(text.size())}, reinterpret_cast<const uint8_t*>(text.data()));
}

void NpzWriter::write(const std::filesystem::path& path) const {
  AtomicFile file(path);
  auto& out = file.stream();
  std::string central;
  uint64_t offset = 0;
  for (const auto& [name, array] : arrays_) {
    const std::string member = name + ".npy";
    const std::string body = npy_bytes(array);
    uLong c = crc32(0L, Z_NULL, 0);
    for (size_t at = 0; at < body.size(); at += (1u << 30))
      c = crc32(c, reinterpret_cast<const Bytef*>(body.data() + at), static_cast<uInt>(std::min<size_t>(1u << 30, body.size() - at)));
    const bool zip64 = body.size() >= 0xffffffffull || offset >= 0xffffffffull;
    std::string local;
    put(local, 0x04034b50, 4); put(local, zip64 ? 45 : 20, 2); put(local, 0, 2); put(local, 0, 2);
    put(local, 0, 2); put(local, 0x21, 2);  // DOS time/date: 1980-01-01 keeps outputs byte-identical
    put(local, c, 4);
    put(local, zip64 ? 0xffffffff : body.size(), 4); put(local, zip64 ? 0xffffffff : body.size(), 4);
    put(local, member.size(), 2); put(local, zip64 ? 20 : 0, 2);
    local += member;
    if (zip64) { put(local, 0x0001, 2); put(local, 16, 2); put(local, body.size(), 8); put(local, body.size(), 8); }
    out.write(local.data(), static_cast<std::streamsize>(local.size()));
    out.write(body.data(), static_cast<std::streamsize>(body.size()));

    std::string cd;
    put(cd, 0x02014b50, 4); put(cd, zip64 ? 45 : 20, 2); put(cd, zip64 ? 45 : 20, 2); put(cd, 0, 2); put(cd, 0, 2);
    put(cd, 0, 2); put(cd, 0x21, 2); put(cd, c, 4);
    put(cd, zip64 ? 0xffffffff : body.size(), 4); put(cd, zip64 ? 0xffffffff : body.size(), 4);
    put(cd, member.size(), 2); put(cd, zip64 ? 28 : 0, 2); put(cd, 0, 2); put(cd, 0, 2); put(cd, 0, 2);
    put(cd, 0, 4); put(cd, zip64 ? 0xffffffff : offset, 4);
    cd += member;
    if (zip64) { put(cd, 0x0001, 2); put(cd, 24, 2); put(cd, body.size(), 8); put(cd, body.size(), 8); put(cd, offset, 8); }
    central += cd;
    offset += local.size() + body.size();
  }
  const uint64_t cd_offset = offset, n = arrays_.size();
  out.write(central.data(), static_cast<std::streamsize>(central.size()));
  std::string tail;
  const bool zip64 = cd_offset >= 0xffffffffull;
  if (zip64) {
    put(tail, 0x06064b50, 4); put(tail, 44, 8); put(tail, 45, 2); put(tail, 45, 2); put(tail, 0, 4); put(tail, 0, 4);
    put(tail, n, 8); put(tail, n, 8); put(tail, central.size(), 8); put(tail, cd_offset, 8);
    put(tail, 0x07064b50, 4); put(tail, 0, 4); put(tail, cd_offset + central.size(), 8); put(tail, 1, 4);
  }
  put(tail, 0x06054b50, 4); put(tail, 0, 2); put(tail, 0, 2); put(tail, n, 2); put(tail, n, 2);
  put(tail, central.size(), 4); put(tail, zip64 ? 0xffffffff : cd_offset, 4); put(tail, 0, 2);
  out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
  file.commit();
}

const NpyArray& npz_require(const NpzArchive& npz, const std::string& name, const std::string& file) {
  auto it = npz.find(name);
  if (it == npz.end()) throw file_error(file, "missing array '" + name + "'");
  return it->second;
}

void npz_check_shape(const NpyArray& a, const std::vector<int64_t>& shape, const std::string& name,
                     const std::string& file) {
  bool ok = a.shape.size() == shape.size();
  for (size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || shape[i] == a.shape[i];
  if (!ok) {
    std::string want = "(";
    for (size_t i = 0; i < shape.size(); ++i) want += (shape[i] < 0 ? std::string("*") : std::to_string(shape[i])) + (i + 1 < shape.size() ? ", " : "");
    throw file_error(file, "array '" + name + "' has shape " + shape_text(a.shape) + ", expected " + want + ")");
  }
}

std::string npz_string(const NpyArray& a) { return std::string(a.data.begin(), a.data.end()); }

}  // namespace lfg
