#include <gtest/gtest.h>

#include <filesystem>

#include "recon/file_read.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

using namespace lfg;

TEST(Npz, RoundTripKeepsDtypeShapeAndValues) {
  const auto dir = test::scratch_dir("npz_roundtrip");
  NpzWriter w;
  w.add<float>("a", {2, 3}, std::vector<float>{1, 2, 3, 4, 5, 6.5f});
  w.add<int32_t>("scalar", {}, std::vector<int32_t>{7});
  w.add<uint8_t>("bytes", {3}, std::vector<uint8_t>{1, 2, 255});
  w.write(dir / "x.npz");
  const auto npz = read_npz(dir / "x.npz");
  ASSERT_EQ(npz.size(), 3u);
  EXPECT_EQ(npz.at("a").dtype, "<f4");
  EXPECT_EQ(npz.at("a").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(npz.at("a").values<float>()[5], 6.5f);
  EXPECT_TRUE(npz.at("scalar").shape.empty());
  EXPECT_EQ(npz.at("scalar").values<int32_t>()[0], 7);
  EXPECT_EQ(npz.at("bytes").values<int32_t>()[2], 255);
}

TEST(Npz, HeaderIsPaddedTo64BytesAsNumpyWrites) {
  NpyArray a{"<f4", {6, 294, 518, 3}, std::vector<uint8_t>(6 * 294 * 518 * 3 * 4)};
  const std::string bytes = npy_bytes(a);
  const size_t header_len = static_cast<uint8_t>(bytes[8]) | (static_cast<uint8_t>(bytes[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_NE(bytes.find("'shape': (6, 294, 518, 3), }"), std::string::npos);
  EXPECT_EQ(bytes[10 + header_len - 1], '\n');
  NpyArray one{"<f4", {5}, std::vector<uint8_t>(20)};
  EXPECT_NE(npy_bytes(one).find("'shape': (5,)"), std::string::npos);
}

TEST(Npz, ReadsReferenceFixtureWrittenByNumpy) {
  const auto path = test::shared_dir() / "fixtures/pi3-tiny/camera_poses.npy";
  LFG_REQUIRE_FILE(path);
  const auto a = read_npy(path);
  EXPECT_EQ(a.dtype, "<f4");
  ASSERT_EQ(a.shape.size(), 4u);
  EXPECT_EQ(a.shape[2], 4);
  const auto v = a.values<float>();
  EXPECT_FLOAT_EQ(v[15], 1.0f);  // homogeneous row of the first pose
}

TEST(Npz, TruncatedArchiveGivesNamedError) {
  const auto dir = test::scratch_dir("npz_truncated");
  NpzWriter w;
  w.add<float>("a", {100}, std::vector<float>(100, 1.0f));
  w.write(dir / "x.npz");
  std::filesystem::resize_file(dir / "x.npz", 200);
  try {
    read_npz(dir / "x.npz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.npz"), std::string::npos);
  }
}

TEST(Npz, FailedWriteLeavesNoFile) {
  NpzWriter w;
  w.add<float>("a", {1}, std::vector<float>{1});
  EXPECT_THROW(w.write("/nonexistent-folder/x.npz"), Error);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-folder/x.npz"));
}

// A prediction's maps go to the file a frame at a time (NpzWriter::add_chunks): the archive is the
// byte-for-byte archive of the same values added as one array, and a producer that hands over
// another number of bytes than the shape says is an error, not a corrupt file.
TEST(Npz, AnArrayWrittenInChunksIsTheArrayWrittenWhole) {
  const auto dir = test::scratch_dir("npz_chunks");
  const std::vector<float> a{1, 2, 3}, b{4, 5, 6};
  NpzWriter whole;
  whole.add<float>("m", {2, 3}, std::vector<float>{1, 2, 3, 4, 5, 6});
  whole.write(dir / "whole.npz");
  NpzWriter chunked;
  chunked.add_chunks("m", "<f4", {2, 3}, [&](const ZipWriter::Sink& sink) {
    sink(a.data(), a.size() * sizeof(float));
    sink(b.data(), b.size() * sizeof(float));
  });
  chunked.write(dir / "chunked.npz");
  EXPECT_EQ(read_file_bytes(dir / "chunked.npz"), read_file_bytes(dir / "whole.npz"));

  NpzWriter short_by_one;
  short_by_one.add_chunks("m", "<f4", {2, 3}, [&](const ZipWriter::Sink& sink) { sink(a.data(), a.size() * sizeof(float)); });
  EXPECT_THROW(short_by_one.write(dir / "short.npz"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "short.npz")) << "nothing is left under the target's name";
}
