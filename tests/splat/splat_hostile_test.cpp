// Hostile 3DGS PLY and .splat files (issue 17).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>

#include "splat/ply_3dgs.h"
#include "splat/splat_file.h"
#include "tests/common/test_support.h"

namespace lfg::splat {
namespace {

namespace fs = std::filesystem;
using test::expect_file_error;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

TEST(SplatHostile, EndHeaderWithoutNewlineCannotUnderflowTheSizeCheck) {
  // The header length counted a newline that was not there, the size check underflowed, and a
  // `count 1e8` header allocated up to 24 GB.
  const fs::path path = test::scratch_dir("splat_hostile_eoh") / "cut.ply";
  std::string header = inria_ply_header(100000000, 0);
  header.pop_back();  // "end_header" is the last thing in the file
  write_text(path, header);
  const long before = peak_rss_mb();
  expect_file_error([&] { read_3dgs_ply(path); }, path.string());
  EXPECT_LT(peak_rss_mb() - before, 100) << "MB of peak resident memory added";
}

TEST(SplatHostile, ControlCharactersInTheHeaderAreNotEchoed) {
  const fs::path dir = test::scratch_dir("splat_hostile_ctrl");
  const std::vector<std::string> headers = {
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float \x1b[2Jx\x07\nend_header\n",
      "ply\nformat \x1b]0;owned\x07 1.0\nend_header\n",
      "ply\nformat binary_little_endian 1.0\n\x01\x02\x03 junk\nend_header\n",
      "ply\nformat binary_little_endian 1.0\n" + std::string(100000, 'A') + "\nend_header\n",
  };
  for (size_t i = 0; i < headers.size(); ++i) {
    const fs::path path = dir / ("h" + std::to_string(i) + ".ply");
    write_text(path, headers[i]);
    SCOPED_TRACE(i);
    expect_file_error([&] { read_3dgs_ply(path); }, path.string());
  }
}

TEST(SplatHostile, DevicesAreRefusedNotReadForever) {
  expect_file_error([] { read_splat_file("/dev/zero"); }, "/dev/zero");
  expect_file_error([] { read_3dgs_ply("/dev/zero"); }, "/dev/zero");
}

TEST(SplatHostile, DegreeZeroWithAnEmptyCoefficientListWrites) {
  // SH degree 0 took the address of an empty vector's first element for a zero-byte memcpy (UBSan).
  const fs::path path = test::scratch_dir("splat_hostile_sh0") / "g.ply";
  std::vector<Gaussian> g(2);
  g[1].position = {1, 2, 3};
  const std::vector<float> no_rest;
  write_3dgs_ply(path, g, 0, &no_rest);
  const Ply3dgs back = read_3dgs_ply(path);
  ASSERT_EQ(back.gaussians.size(), 2u);
  EXPECT_EQ(back.gaussians[1].position, g[1].position);
}

}  // namespace
}  // namespace lfg::splat
