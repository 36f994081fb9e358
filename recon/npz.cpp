#include "recon/npz.h"

#include <zlib.h>

#include <algorithm>

#include "recon/atomic_file.h"
#include "recon/file_read.h"
#include "recon/half_float.h"
#include "recon/npy_header.h"

namespace lfg {
namespace {

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  return s + ")";
}

// A dtype in the one spelling values() and the writer use: '|' for single bytes, '<' otherwise.
std::string canonical_dtype(const std::string& dtype, const std::string& where) {
  const size_t size = npy_item_size(dtype, where);
  return std::string(1, size == 1 ? '|' : '<') + dtype.substr(1);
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
  if (header_len > size - offset) throw file_error(where, "truncated .npy header");
  const NpyHeader header =
      parse_npy_header(std::string(reinterpret_cast<const char*>(bytes + offset), header_len), where);
  if (header.fortran_order) throw file_error(where, "Fortran-order arrays are not supported");
  NpyArray a;
  a.dtype = canonical_dtype(header.dtype, where);
  a.shape = header.shape;
  // The element count, checked against the bytes present before anything is allocated.
  const size_t data_at = offset + header_len, available = size - data_at, item = a.item_size();
  const bool empty = std::find(a.shape.begin(), a.shape.end(), 0) != a.shape.end();
  // A scalar (shape ()) is one element, and it too must be present.
  const auto truncated = [&] {
    return file_error(where, "array data is truncated: shape " + shape_text(a.shape) + " of " + a.dtype +
                                 " needs more than the " + std::to_string(available) + " bytes present");
  };
  uint64_t count = empty ? 0 : 1;
  if (!empty && available < item) throw truncated();
  for (size_t i = 0; i < a.shape.size() && !empty; ++i) {
    const uint64_t d = static_cast<uint64_t>(a.shape[i]);
    if (count > available / item / d) throw truncated();
    count *= d;
  }
  a.data.assign(bytes + data_at, bytes + data_at + count * item);
  return a;
}

uint64_t le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void put(std::string& s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// zlib's CRC-32 over any length (its length argument is 32-bit).
uint32_t crc32_of(const uint8_t* data, size_t size) {
  uLong c = crc32(0L, Z_NULL, 0);
  for (size_t at = 0; at < size; at += (1u << 30))
    c = crc32(c, data + at, static_cast<uInt>(std::min<size_t>(1u << 30, size - at)));
  return static_cast<uint32_t>(c);
}

// Inflates a deflated ZIP member that must come to exactly `usize` bytes. The output grows as data
// comes out, so a directory claiming 4 GB for a small member costs only what the member inflates to.
std::vector<uint8_t> inflate_member(const uint8_t* in, uint64_t csize, uint64_t usize, const std::string& where,
                                    const std::string& name) {
  // Deflate expands at most 1032:1, so a larger claim is refused before any work.
  if (usize / 1032 > csize + 1) throw file_error(where, "ZIP member " + name + " claims an impossible uncompressed size");
  z_stream zs{};
  if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw file_error(where, "cannot start decompressing ZIP member " + name);
  constexpr uint64_t kInputStep = 1u << 30;
  std::vector<uint8_t> out, chunk(1u << 20);
  out.reserve(static_cast<size_t>(std::min<uint64_t>(usize, 64u << 20)));
  uint64_t consumed = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    if (zs.avail_in == 0 && consumed < csize) {
      const uint64_t n = std::min(kInputStep, csize - consumed);
      zs.next_in = const_cast<Bytef*>(in + consumed);
      zs.avail_in = static_cast<uInt>(n);
      consumed += n;
    }
    zs.next_out = chunk.data();
    zs.avail_out = static_cast<uInt>(chunk.size());
    rc = inflate(&zs, Z_NO_FLUSH);
    const size_t got = chunk.size() - zs.avail_out;
    if (got > usize - out.size()) break;  // more data than the directory says
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(got));
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END || out.size() != usize)
    throw file_error(where, "cannot inflate ZIP member " + name + " (corrupt data or a wrong size in the directory)");
  return out;
}

}  // namespace

int64_t NpyArray::count() const {
  int64_t n = 1;
  for (auto d : shape)
    if (d < 0 || __builtin_mul_overflow(n, d, &n)) throw Error("array shape " + shape_text(shape) + " has no valid size");
  return n;
}

size_t NpyArray::item_size() const { return npy_item_size(dtype, "array"); }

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
  else if (dtype == "|i1") convert(int8_t{});
  else if (dtype == "<u4") convert(uint32_t{});
  else if (dtype == "<u8") convert(uint64_t{});
  else if (dtype == "<f2") {
    const uint8_t* src = data.data();
    for (int64_t i = 0; i < n; ++i) out[i] = static_cast<T>(half_to_float(static_cast<uint16_t>(src[2 * i] | (src[2 * i + 1] << 8))));
  } else throw Error("array of dtype '" + printable_excerpt(dtype, 16) + "' cannot be converted to numbers");
  return out;
}
template std::vector<float> NpyArray::values<float>() const;
template std::vector<double> NpyArray::values<double>() const;
template std::vector<int32_t> NpyArray::values<int32_t>() const;
template std::vector<int64_t> NpyArray::values<int64_t>() const;
template std::vector<uint8_t> NpyArray::values<uint8_t>() const;
template std::vector<uint16_t> NpyArray::values<uint16_t>() const;

NpyArray read_npy(const std::filesystem::path& path) {
  const auto bytes = read_file_bytes(path);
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
  const auto bytes = read_file_bytes(path);
  const std::string where = path.string();
  const uint64_t size = bytes.size();
  // Is [at, at + n) inside the file? Written so that hostile offsets cannot wrap around.
  auto inside = [size](uint64_t at, uint64_t n) { return at <= size && n <= size - at; };
  // Find the end-of-central-directory record (and its ZIP64 form when present).
  if (size < 22) throw file_error(where, "not an .npz archive (too short)");
  int64_t eocd = -1;
  for (int64_t i = static_cast<int64_t>(size) - 22; i >= 0 && i >= static_cast<int64_t>(size) - 65557; --i)
    if (le(&bytes[i], 4) == 0x06054b50) { eocd = i; break; }
  if (eocd < 0) throw file_error(where, "not an .npz archive (no ZIP directory)");
  uint64_t entries = le(&bytes[eocd + 10], 2), cd_offset = le(&bytes[eocd + 16], 4);
  if (cd_offset == 0xffffffff || entries == 0xffff) {
    const int64_t loc = eocd - 20;
    if (loc < 0 || le(&bytes[loc], 4) != 0x07064b50) throw file_error(where, "broken ZIP64 directory");
    const uint64_t z64 = le(&bytes[loc + 8], 8);
    if (!inside(z64, 56) || le(&bytes[z64], 4) != 0x06064b50) throw file_error(where, "broken ZIP64 directory");
    entries = le(&bytes[z64 + 32], 8);
    cd_offset = le(&bytes[z64 + 48], 8);
  }
  NpzArchive out;
  std::map<uint64_t, uint64_t> used;  // members' byte ranges [local header, end of data)
  uint64_t p = cd_offset;
  for (uint64_t e = 0; e < entries; ++e) {
    if (!inside(p, 46) || le(&bytes[p], 4) != 0x02014b50) throw file_error(where, "corrupt ZIP directory");
    const int method = static_cast<int>(le(&bytes[p + 10], 2));
    const uint32_t crc = static_cast<uint32_t>(le(&bytes[p + 16], 4));
    uint64_t csize = le(&bytes[p + 20], 4), usize = le(&bytes[p + 24], 4);
    const uint64_t name_len = le(&bytes[p + 28], 2), extra_len = le(&bytes[p + 30], 2), comment_len = le(&bytes[p + 32], 2);
    uint64_t local = le(&bytes[p + 42], 4);
    if (!inside(p + 46, name_len + extra_len + comment_len)) throw file_error(where, "corrupt ZIP directory");
    std::string name(reinterpret_cast<const char*>(&bytes[p + 46]), name_len);
    const std::string shown = "'" + printable_excerpt(name) + "'";
    // ZIP64 extra field: the 0xffffffff fields follow in order usize, csize, local offset.
    const uint64_t extra_end = p + 46 + name_len + extra_len;
    for (uint64_t x = p + 46 + name_len; x + 4 <= extra_end;) {
      const uint64_t id = le(&bytes[x], 2), len = le(&bytes[x + 2], 2);
      if (len > extra_end - x - 4) throw file_error(where, "corrupt ZIP64 field of member " + shown);
      if (id == 0x0001) {
        uint64_t f = x + 4;
        const uint64_t f_end = f + len;
        auto next = [&](uint64_t& field) {
          if (field != 0xffffffff) return;
          if (f_end - f < 8) throw file_error(where, "corrupt ZIP64 field of member " + shown);
          field = le(&bytes[f], 8);
          f += 8;
        };
        next(usize);
        next(csize);
        next(local);
      }
      x += 4 + len;
    }
    p += 46 + name_len + extra_len + comment_len;
    if (!inside(local, 30) || le(&bytes[local], 4) != 0x04034b50) throw file_error(where, "corrupt ZIP member " + shown);
    const uint64_t data_at = local + 30 + le(&bytes[local + 26], 2) + le(&bytes[local + 28], 2);
    if (!inside(data_at, csize)) throw file_error(where, "ZIP member " + shown + " is truncated");
    // Members may not share bytes: directory entries all pointing at one member would multiply it.
    const auto after = used.lower_bound(local);
    if ((after != used.end() && after->first < data_at + csize) ||
        (after != used.begin() && std::prev(after)->second > local))
      throw file_error(where, "ZIP member " + shown + " overlaps another member");
    used[local] = data_at + csize;
    std::vector<uint8_t> raw;
    if (method == 0) {
      if (usize != csize) throw file_error(where, "stored ZIP member " + shown + " has two different sizes");
      raw.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_at),
                 bytes.begin() + static_cast<std::ptrdiff_t>(data_at + csize));
    } else if (method == 8) {
      raw = inflate_member(&bytes[data_at], csize, usize, where, shown);
    } else {
      throw file_error(where, "ZIP member " + shown + " uses unsupported compression " + std::to_string(method));
    }
    if (crc32_of(raw.data(), raw.size()) != crc)
      throw file_error(where, "ZIP member " + shown + " fails its CRC-32 check: the file is corrupt");
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    out[name] = parse_npy(raw.data(), raw.size(), where + ":" + printable_excerpt(name));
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

void NpzWriter::write(const std::filesystem::path& path, Zip64 zip64_mode) const {
  AtomicFile file(path);
  auto& out = file.stream();
  std::string central;
  uint64_t offset = 0;
  for (const auto& [name, array] : arrays_) {
    const std::string member = name + ".npy";
    const std::string body = npy_bytes(array);
    const uint32_t c = crc32_of(reinterpret_cast<const uint8_t*>(body.data()), body.size());
    const bool zip64 = zip64_mode == Zip64::Always || body.size() >= 0xffffffffull || offset >= 0xffffffffull;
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
  const bool zip64 = zip64_mode == Zip64::Always || cd_offset >= 0xffffffffull;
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
