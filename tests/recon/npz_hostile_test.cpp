// Hostile .npy/.npz input (issue 17): each case once crashed, hung, allocated without bound or was
// silently accepted. Each must now give one clean lfg::Error naming the file, within bounded memory.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "recon/npz.h"
#include "tests/common/test_support.h"
#include "tests/common/zip_builder.h"

using namespace lfg;
using lfg::test::expect_file_error;
using namespace lfg::test::zip;

namespace {

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A .npy version 2 header (4-byte length) around any dict text, with no data.
std::string npy_v2(const std::string& dict) {
  std::string out("\x93NUMPY\x02\x00", 8);
  put(out, dict.size(), 4);
  return out + dict;
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

}  // namespace

TEST(NpzHostile, HugeDtypeAndShapeTextGiveErrorsNotStackOverflow) {
  // std::regex recursed once per character: a 60,000-character dtype and a 200,000-digit shape
  // overflowed the stack (SIGSEGV).
  const auto dir = test::scratch_dir("npz_hostile_regex");
  const auto descr = dir / "descr.npy", shape = dir / "shape.npy";
  write_bytes(descr, npy_v2("{'descr': '<" + std::string(60000, 'f') + "', 'fortran_order': False, 'shape': (1,), }"));
  write_bytes(shape, npy_v2("{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::string(200000, '7') + ",), }"));
  expect_file_error([&] { read_npy(descr); }, descr.string());
  const std::string m = expect_file_error([&] { read_npy(shape); }, shape.string());
  EXPECT_NE(m.find("larger than 2^48"), std::string::npos) << m;
}

TEST(NpzHostile, MalformedHeadersNameTheFileNotTheParser) {
  // These once surfaced as "stoul", "stoll" and "cannot convert dtype '<f0'" with no file named.
  const auto dir = test::scratch_dir("npz_hostile_header");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"dtype_f0", "{'descr': '<f0', 'fortran_order': False, 'shape': (1,), }"},
      {"dtype_fx", "{'descr': '<fx', 'fortran_order': False, 'shape': (1,), }"},
      {"dtype_control", "{'descr': '<f\x01\x1b[2J', 'fortran_order': False, 'shape': (1,), }"},
      {"shape_word", "{'descr': '<f4', 'fortran_order': False, 'shape': (3, x), }"},
      {"shape_negative", "{'descr': '<f4', 'fortran_order': False, 'shape': (-3,), }"},
      {"no_shape", "{'descr': '<f4', 'fortran_order': False, }"},
      {"not_a_dict", "descr <f4 shape 3"},
  };
  for (const auto& [name, dict] : cases) {
    const auto path = dir / (name + ".npy");
    write_bytes(path, npy_v2(dict));
    SCOPED_TRACE(name);
    expect_file_error([&] { read_npy(path); }, path.string());
  }
}

TEST(NpzHostile, ShapeLargerThanTheDataIsRefusedBeforeAllocating) {
  const auto dir = test::scratch_dir("npz_hostile_shape");
  const auto path = dir / "big.npy";
  // 2^40 x 2^40 floats: the product overflows 64 bits; the old count() multiplied into a negative size.
  write_bytes(path, npy_v2("{'descr': '<f4', 'fortran_order': False, 'shape': (1099511627776, 1099511627776), }"));
  const std::string m = expect_file_error([&] { read_npy(path); }, path.string());
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
}


TEST(NpzHostile, AScalarWithoutItsBytesIsRefused) {
  // Found by fuzz_npy: shape () skipped the size check, so an 8-byte scalar was copied from 6 bytes.
  const auto dir = test::scratch_dir("npz_hostile_scalar");
  const auto path = dir / "scalar.npy";
  write_bytes(path, npy_v2("{'descr': '<f8', 'fortran_order': False, 'shape': (), }") + std::string(6, '\0'));
  const std::string m = expect_file_error([&] { read_npy(path); }, path.string());
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  write_bytes(path, npy_v2("{'descr': '<f8', 'fortran_order': False, 'shape': (), }") + std::string(8, '\0'));
  EXPECT_EQ(read_npy(path).data.size(), 8u) << "a whole scalar still reads";
}
TEST(NpzHostile, Float16ArraysAreReadAsFloat) {
  const auto dir = test::scratch_dir("npz_hostile_f2");
  std::string npy = npy_v2("{'descr': '<f2', 'fortran_order': False, 'shape': (4,), }");
  for (uint16_t h : {0x3c00, 0xc100, 0x7bff, 0x0001}) put(npy, h, 2);  // 1, -2.5, 65504, 2^-24
  write_bytes(dir / "half.npy", npy);
  const NpyArray a = read_npy(dir / "half.npy");
  const auto v = a.values<float>();
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], 1.0f);
  EXPECT_EQ(v[1], -2.5f);
  EXPECT_EQ(v[2], 65504.0f);
  EXPECT_EQ(v[3], std::ldexp(1.0f, -24));
}

TEST(NpzHostile, OverwrittenPayloadFailsTheCrcCheck) {
  // The CRC-32 was written but never checked: a corrupted payload was accepted (exit 0).
  const auto dir = test::scratch_dir("npz_hostile_crc");
  NpzWriter w;
  w.add<float>("a", {64}, std::vector<float>(64, 1.0f));
  w.write(dir / "x.npz");
  std::string bytes = read_bytes(dir / "x.npz");
  const size_t data_at = bytes.find("\n", bytes.find("NUMPY")) + 1;  // first payload byte of member a
  bytes[data_at + 10] ^= 0x40;
  write_bytes(dir / "x.npz", bytes);
  const std::string m = expect_file_error([&] { read_npz(dir / "x.npz"); }, (dir / "x.npz").string());
  EXPECT_NE(m.find("CRC-32"), std::string::npos) << m;
}

TEST(NpzHostile, DeflatedMemberClaimingGigabytesAllocatesOnlyWhatItInflatesTo) {
  // A directory claiming 4 GB for a small member made the reader allocate 4.4 GB up front.
  const auto dir = test::scratch_dir("npz_hostile_inflate");
  NpyArray small{"<f4", {1000}, std::vector<uint8_t>(4000, 0)};
  const std::string body = npy_bytes(small);
  ZipMember m;
  m.data = deflate_raw(std::string(512 << 10, '\0') + body);  // about 520 KB inflated, a few KB stored
  m.method = 8;
  m.crc = 0;
  m.usize = 0xfffffff0;
  const auto path = dir / "claim.npz";
  write_bytes(path, zip_archive(m));
  const long before = peak_rss_mb();
  expect_file_error([&] { read_npz(path); }, path.string());
  EXPECT_LT(peak_rss_mb() - before, 200) << "MB of peak resident memory added by a " << m.data.size() << "-byte member";
}

TEST(NpzHostile, DeflatedMemberRoundTrips) {
  // The incremental inflater reads what numpy.savez_compressed writes: a genuine deflated member.
  const auto dir = test::scratch_dir("npz_hostile_deflate_ok");
  std::vector<float> values(300000);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i % 97);
  NpyArray a{"<f4", {static_cast<int64_t>(values.size())}, std::vector<uint8_t>(values.size() * 4)};
  std::memcpy(a.data.data(), values.data(), a.data.size());
  const std::string body = npy_bytes(a);
  ZipMember m;
  m.data = deflate_raw(body);
  m.method = 8;
  m.crc = crc_of(body);
  m.usize = body.size();
  write_bytes(dir / "ok.npz", zip_archive(m));
  const auto npz = read_npz(dir / "ok.npz");
  EXPECT_EQ(npz.at("a").values<float>(), values);
}

TEST(NpzHostile, WrappingOffsetsAreRefused) {
  // Offsets near 2^64 wrapped the bounds checks (z64 + 56, local + 30) into reads before the buffer.
  const auto dir = test::scratch_dir("npz_hostile_wrap");
  const std::string body = npy_bytes(NpyArray{"<f4", {1}, std::vector<uint8_t>(4, 0)});
  ZipMember m;
  m.data = body;
  m.crc = crc_of(body);
  m.usize = body.size();
  m.zip64_local = true;
  m.local_offset = 0xfffffffffffffff0ull;
  write_bytes(dir / "local.npz", zip_archive(m));
  expect_file_error([&] { read_npz(dir / "local.npz"); }, (dir / "local.npz").string());

  // An EOCD whose ZIP64 locator points 10 bytes short of 2^64.
  std::string z;
  put(z, 0x07064b50, 4); put(z, 0, 4); put(z, 0xfffffffffffffff6ull, 8); put(z, 1, 4);
  put(z, 0x06054b50, 4); put(z, 0, 2); put(z, 0, 2); put(z, 0xffff, 2); put(z, 0xffff, 2);
  put(z, 0, 4); put(z, 0xffffffff, 4); put(z, 0, 2);
  write_bytes(dir / "z64.npz", z);
  expect_file_error([&] { read_npz(dir / "z64.npz"); }, (dir / "z64.npz").string());
}

TEST(NpzHostile, DirectoryEntriesSharingOneMemberAreRefused) {
  // Thousands of entries pointing at one big member would multiply it in memory.
  const auto dir = test::scratch_dir("npz_hostile_overlap");
  const std::string body = npy_bytes(NpyArray{"<f4", {1}, std::vector<uint8_t>(4, 0)});
  ZipMember m;
  m.data = body;
  m.crc = crc_of(body);
  m.usize = body.size();
  std::string zip = zip_archive(m);
  // Duplicate the central directory entry (it starts at the local record's end) under another name.
  const size_t cd_at = 30 + m.name.size() + body.size(), cd_len = 46 + m.name.size();
  std::string second = zip.substr(cd_at, cd_len);
  second[46] = 'b';
  std::string out = zip.substr(0, cd_at + cd_len) + second;
  put(out, 0x06054b50, 4); put(out, 0, 2); put(out, 0, 2); put(out, 2, 2); put(out, 2, 2);
  put(out, 2 * cd_len, 4); put(out, cd_at, 4); put(out, 0, 2);
  write_bytes(dir / "twice.npz", out);
  const std::string msg = expect_file_error([&] { read_npz(dir / "twice.npz"); }, (dir / "twice.npz").string());
  EXPECT_NE(msg.find("overlaps"), std::string::npos) << msg;
}

TEST(NpzHostile, DeviceFilesAreRefusedNotReadForever) {
  // `--pred /dev/zero` read forever (4.2 GB after 58 s).
  expect_file_error([] { read_npz("/dev/zero"); }, "/dev/zero");
  const auto dir = test::scratch_dir("npz_hostile_folder");
  expect_file_error([&] { read_npz(dir); }, dir.string());
}

TEST(NpzHostile, Zip64FormRoundTrips) {
  // The writer's ZIP64 records (needed past 4 GB) on a small file, read back through the reader's
  // bounds-checked ZIP64 path.
  const auto dir = test::scratch_dir("npz_zip64");
  NpzWriter w;
  w.add<float>("a", {3}, std::vector<float>{1, 2, 3});
  w.add<int32_t>("b", {2}, std::vector<int32_t>{-4, 5});
  w.write(dir / "z.npz", NpzWriter::Zip64::Always);
  EXPECT_NE(read_bytes(dir / "z.npz").find(std::string("\x50\x4b\x06\x06", 4)), std::string::npos) << "no ZIP64 record";
  const auto npz = read_npz(dir / "z.npz");
  EXPECT_EQ(npz.at("a").values<float>(), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(npz.at("b").values<int32_t>(), (std::vector<int32_t>{-4, 5}));
}
