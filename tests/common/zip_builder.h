#pragma once
// Hand-built ZIP archives for tests and fuzz seeds: one member, stored or deflated, with every field
// free to lie (sizes, CRC, offsets), which the project's writer never does.
#include <zlib.h>

#include <cstdint>
#include <string>

namespace lfg::test::zip {

inline void put(std::string& s, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// A one-member ZIP archive laid out as numpy.savez does, with every field a test may want to lie in.
struct ZipMember {
  std::string name = "a.npy";
  std::string data;         // the member's bytes as stored (already deflated for method 8)
  int method = 0;
  uint32_t crc = 0;
  uint64_t usize = 0;       // uncompressed size announced in the directory
  uint64_t local_offset = 0;
  bool zip64_local = false;  // announce the local offset through a ZIP64 extra field
};

inline std::string zip_archive(const ZipMember& m) {
  std::string out;
  put(out, 0x04034b50, 4); put(out, 20, 2); put(out, 0, 2); put(out, m.method, 2); put(out, 0, 4);
  put(out, m.crc, 4); put(out, m.data.size(), 4); put(out, m.usize, 4);
  put(out, m.name.size(), 2); put(out, 0, 2);
  out += m.name + m.data;
  const uint64_t cd_offset = out.size();
  std::string cd;
  put(cd, 0x02014b50, 4); put(cd, 20, 2); put(cd, 20, 2); put(cd, 0, 2); put(cd, m.method, 2); put(cd, 0, 4);
  put(cd, m.crc, 4); put(cd, m.data.size(), 4); put(cd, m.usize, 4);
  put(cd, m.name.size(), 2); put(cd, m.zip64_local ? 12 : 0, 2); put(cd, 0, 2); put(cd, 0, 2); put(cd, 0, 2);
  put(cd, 0, 4); put(cd, m.zip64_local ? 0xffffffff : m.local_offset, 4);
  cd += m.name;
  if (m.zip64_local) { put(cd, 0x0001, 2); put(cd, 8, 2); put(cd, m.local_offset, 8); }
  out += cd;
  put(out, 0x06054b50, 4); put(out, 0, 2); put(out, 0, 2); put(out, 1, 2); put(out, 1, 2);
  put(out, cd.size(), 4); put(out, cd_offset, 4); put(out, 0, 2);
  return out;
}

inline uint32_t crc_of(const std::string& s) {
  return static_cast<uint32_t>(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}

inline std::string deflate_raw(const std::string& s) {
  z_stream zs{};
  deflateInit2(&zs, 9, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, s.size()), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.data()));
  zs.avail_in = static_cast<uInt>(s.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

}  // namespace lfg::test::zip
