#include "recon/zip_archive.h"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "recon/error.h"
#include "recon/file_read.h"

namespace lfg {
namespace {

uint64_t le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void put(std::string& s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// zlib's CRC-32 over any length (its length argument is 32-bit), continuing from C.
uint32_t crc32_of(const uint8_t* data, size_t size, uLong c = crc32(0L, Z_NULL, 0)) {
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

void ZipWriter::add(const std::string& member, const void* data, size_t size) {
  add(member, size, [data, size](const Sink& sink) { sink(data, size); });
}

void ZipWriter::add(const std::string& member, uint64_t size, const Chunks& chunks) {
  uint32_t c = crc32_of(nullptr, 0);
  uint64_t produced = 0;
  chunks([&](const void* data, size_t n) {
    c = crc32_of(static_cast<const uint8_t*>(data), n, c);
    produced += n;
  });
  if (produced != size) throw Error("ZIP member " + member + ": " + std::to_string(produced) + " bytes made, " +
                                    std::to_string(size) + " announced");
  const bool zip64 = zip64_ == Zip64::Always || size >= 0xffffffffull || offset_ >= 0xffffffffull;
  const uint64_t offset = offset_;
  std::string local;
  put(local, 0x04034b50, 4); put(local, zip64 ? 45 : 20, 2); put(local, 0, 2); put(local, 0, 2);
  put(local, 0, 2); put(local, 0x21, 2);  // DOS time/date: 1980-01-01 keeps outputs byte-identical
  put(local, c, 4);
  put(local, zip64 ? 0xffffffff : size, 4); put(local, zip64 ? 0xffffffff : size, 4);
  put(local, member.size(), 2); put(local, zip64 ? 20 : 0, 2);
  local += member;
  if (zip64) { put(local, 0x0001, 2); put(local, 16, 2); put(local, size, 8); put(local, size, 8); }
  out_.write(local.data(), static_cast<std::streamsize>(local.size()));
  chunks([this](const void* data, size_t n) { out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n)); });

  std::string cd;
  put(cd, 0x02014b50, 4); put(cd, zip64 ? 45 : 20, 2); put(cd, zip64 ? 45 : 20, 2); put(cd, 0, 2); put(cd, 0, 2);
  put(cd, 0, 2); put(cd, 0x21, 2); put(cd, c, 4);
  put(cd, zip64 ? 0xffffffff : size, 4); put(cd, zip64 ? 0xffffffff : size, 4);
  put(cd, member.size(), 2); put(cd, zip64 ? 28 : 0, 2); put(cd, 0, 2); put(cd, 0, 2); put(cd, 0, 2);
  put(cd, 0, 4); put(cd, zip64 ? 0xffffffff : offset, 4);
  cd += member;
  if (zip64) { put(cd, 0x0001, 2); put(cd, 24, 2); put(cd, size, 8); put(cd, size, 8); put(cd, offset, 8); }
  central_ += cd;
  offset_ += local.size() + size;
  ++members_;
}

void ZipWriter::finish() {
  const uint64_t cd_offset = offset_, n = members_;
  out_.write(central_.data(), static_cast<std::streamsize>(central_.size()));
  std::string tail;
  const bool zip64 = zip64_ == Zip64::Always || cd_offset >= 0xffffffffull;
  if (zip64) {
    put(tail, 0x06064b50, 4); put(tail, 44, 8); put(tail, 45, 2); put(tail, 45, 2); put(tail, 0, 4); put(tail, 0, 4);
    put(tail, n, 8); put(tail, n, 8); put(tail, central_.size(), 8); put(tail, cd_offset, 8);
    put(tail, 0x07064b50, 4); put(tail, 0, 4); put(tail, cd_offset + central_.size(), 8); put(tail, 1, 4);
  }
  put(tail, 0x06054b50, 4); put(tail, 0, 2); put(tail, 0, 2); put(tail, n, 2); put(tail, n, 2);
  put(tail, central_.size(), 4); put(tail, zip64 ? 0xffffffff : cd_offset, 4); put(tail, 0, 2);
  out_.write(tail.data(), static_cast<std::streamsize>(tail.size()));
}

ZipReader::ZipReader(const std::filesystem::path& path, const std::string& kind)
    : where_(path.string()), size_(regular_file_size(path)), in_(path, std::ios::binary) {
  if (!in_) throw file_error(where_, "cannot open file");
  const std::string& where = where_;
  const uint64_t size = size_;
  auto inside = [this](uint64_t at, uint64_t n) { return this->inside(at, n); };
  // Find the end-of-central-directory record (and its ZIP64 form when present) in the file's tail.
  if (size < 22) throw file_error(where, "not " + kind + " (too short)");
  const uint64_t tail_at = size > 65557 ? size - 65557 : 0;  // the record and a comment of up to 65535 bytes
  const std::vector<uint8_t> tail = read(tail_at, size - tail_at);
  int64_t eocd = -1;
  for (int64_t i = static_cast<int64_t>(tail.size()) - 22; i >= 0; --i)
    if (le(&tail[i], 4) == 0x06054b50) { eocd = i; break; }
  if (eocd < 0) throw file_error(where, "not " + kind + " (no ZIP directory)");
  uint64_t entries = le(&tail[eocd + 10], 2), cd_offset = le(&tail[eocd + 16], 4);
  const uint64_t eocd_at = tail_at + static_cast<uint64_t>(eocd);
  if (cd_offset == 0xffffffff || entries == 0xffff) {
    if (eocd_at < 20) throw file_error(where, "broken ZIP64 directory");
    const auto loc = read(eocd_at - 20, 20);
    if (le(&loc[0], 4) != 0x07064b50) throw file_error(where, "broken ZIP64 directory");
    const uint64_t z64_at = le(&loc[8], 8);
    if (!inside(z64_at, 56)) throw file_error(where, "broken ZIP64 directory");
    const auto z64 = read(z64_at, 56);
    if (le(&z64[0], 4) != 0x06064b50) throw file_error(where, "broken ZIP64 directory");
    entries = le(&z64[32], 8);
    cd_offset = le(&z64[48], 8);
  }
  // The central directory lies before the end record; a directory said to start past it is corrupt.
  if (cd_offset > eocd_at) throw file_error(where, "corrupt ZIP directory");
  const std::vector<uint8_t> bytes = read(cd_offset, eocd_at - cd_offset);
  // Is [at, at + n) inside the directory read (offsets relative to cd_offset)?
  auto in_directory = [&bytes](uint64_t at, uint64_t n) { return at <= bytes.size() && n <= bytes.size() - at; };
  std::map<uint64_t, uint64_t> used;  // members' byte ranges [local header, end of data)
  uint64_t p = 0;
  for (uint64_t e = 0; e < entries; ++e) {
    if (!in_directory(p, 46) || le(&bytes[p], 4) != 0x02014b50) throw file_error(where, "corrupt ZIP directory");
    ZipEntry m;
    m.method = static_cast<int>(le(&bytes[p + 10], 2));
    m.crc = static_cast<uint32_t>(le(&bytes[p + 16], 4));
    uint64_t csize = le(&bytes[p + 20], 4), usize = le(&bytes[p + 24], 4);
    const uint64_t name_len = le(&bytes[p + 28], 2), extra_len = le(&bytes[p + 30], 2), comment_len = le(&bytes[p + 32], 2);
    uint64_t local = le(&bytes[p + 42], 4);
    if (!in_directory(p + 46, name_len + extra_len + comment_len)) throw file_error(where, "corrupt ZIP directory");
    m.name.assign(reinterpret_cast<const char*>(&bytes[p + 46]), name_len);
    const std::string shown = "'" + printable_excerpt(m.name) + "'";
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
    if (!inside(local, 30)) throw file_error(where, "corrupt ZIP member " + shown);
    const auto header = read(local, 30);
    if (le(&header[0], 4) != 0x04034b50) throw file_error(where, "corrupt ZIP member " + shown);
    const uint64_t data_at = local + 30 + le(&header[26], 2) + le(&header[28], 2);
    if (!inside(data_at, csize)) throw file_error(where, "ZIP member " + shown + " is truncated");
    // Members may not share bytes: directory entries all pointing at one member would multiply it.
    const auto after = used.lower_bound(local);
    if ((after != used.end() && after->first < data_at + csize) ||
        (after != used.begin() && std::prev(after)->second > local))
      throw file_error(where, "ZIP member " + shown + " overlaps another member");
    used[local] = data_at + csize;
    if (m.method == 0 && usize != csize) throw file_error(where, "stored ZIP member " + shown + " has two different sizes");
    if (m.method != 0 && m.method != 8)
      throw file_error(where, "ZIP member " + shown + " uses unsupported compression " + std::to_string(m.method));
    m.data_at = data_at;
    m.csize = csize;
    m.usize = usize;
    members_.push_back(std::move(m));
  }
}

std::vector<uint8_t> ZipReader::read(uint64_t at, uint64_t n) {
  if (!inside(at, n)) throw file_error(where_, "read past the end of the file");
  std::vector<uint8_t> out(static_cast<size_t>(n));
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(at));
  if (n > 0 && !in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n)))
    throw file_error(where_, "read error (the file shrank while being read?)");
  return out;
}

std::vector<uint8_t> ZipReader::bytes(const ZipEntry& m) {
  const std::string shown = "'" + printable_excerpt(m.name) + "'";
  std::vector<uint8_t> raw = read(m.data_at, m.csize);
  if (m.method == 8) raw = inflate_member(raw.data(), m.csize, m.usize, where_, shown);
  if (crc32_of(raw.data(), raw.size()) != m.crc)
    throw file_error(where_, "ZIP member " + shown + " fails its CRC-32 check: the file is corrupt");
  return raw;
}

void read_zip(const std::filesystem::path& path, const std::string& kind,
              const std::function<void(const std::string& name, std::vector<uint8_t>&& bytes)>& member) {
  ZipReader zip(path, kind);
  for (const ZipEntry& m : zip.members()) member(m.name, zip.bytes(m));
}

}  // namespace lfg
