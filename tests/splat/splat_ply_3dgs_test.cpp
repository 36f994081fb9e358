// The INRIA 3DGS PLY: byte-exact header, round trips within float precision, readable errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "recon/error.h"
#include "splat/ply_3dgs.h"
#include "tests/splat/random_gaussians.h"
#include "tests/common/test_support.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

// The header of graphdeco-inria/gaussian-splatting for SH degree 3 (../shared/notes/formats.md §1:
// no comments, x y z nx ny nz f_dc_0..2 f_rest_0..44 opacity scale_0..2 rot_0..3, all float).
const char* const kInriaHeader3 =
    "ply\n"
    "format binary_little_endian 1.0\n"
    "element vertex 3\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "property float nx\n"
    "property float ny\n"
    "property float nz\n"
    "property float f_dc_0\n"
    "property float f_dc_1\n"
    "property float f_dc_2\n"
    "property float f_rest_0\n"
    "property float f_rest_1\n"
    "property float f_rest_2\n"
    "property float f_rest_3\n"
    "property float f_rest_4\n"
    "property float f_rest_5\n"
    "property float f_rest_6\n"
    "property float f_rest_7\n"
    "property float f_rest_8\n"
    "property float f_rest_9\n"
    "property float f_rest_10\n"
    "property float f_rest_11\n"
    "property float f_rest_12\n"
    "property float f_rest_13\n"
    "property float f_rest_14\n"
    "property float f_rest_15\n"
    "property float f_rest_16\n"
    "property float f_rest_17\n"
    "property float f_rest_18\n"
    "property float f_rest_19\n"
    "property float f_rest_20\n"
    "property float f_rest_21\n"
    "property float f_rest_22\n"
    "property float f_rest_23\n"
    "property float f_rest_24\n"
    "property float f_rest_25\n"
    "property float f_rest_26\n"
    "property float f_rest_27\n"
    "property float f_rest_28\n"
    "property float f_rest_29\n"
    "property float f_rest_30\n"
    "property float f_rest_31\n"
    "property float f_rest_32\n"
    "property float f_rest_33\n"
    "property float f_rest_34\n"
    "property float f_rest_35\n"
    "property float f_rest_36\n"
    "property float f_rest_37\n"
    "property float f_rest_38\n"
    "property float f_rest_39\n"
    "property float f_rest_40\n"
    "property float f_rest_41\n"
    "property float f_rest_42\n"
    "property float f_rest_43\n"
    "property float f_rest_44\n"
    "property float opacity\n"
    "property float scale_0\n"
    "property float scale_1\n"
    "property float scale_2\n"
    "property float rot_0\n"
    "property float rot_1\n"
    "property float rot_2\n"
    "property float rot_3\n"
    "end_header\n";

using test::random_gaussians;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SplatPly3dgs, HeaderIsByteExactInria) {
  EXPECT_EQ(inria_ply_header(3), kInriaHeader3);
  const fs::path path = test::scratch_dir("ply_header") / "three.ply";
  write_3dgs_ply(path, random_gaussians(3, 1));
  const std::string bytes = read_bytes(path);
  ASSERT_EQ(bytes.size(), std::string(kInriaHeader3).size() + 3 * 248);  // 62 floats per splat
  EXPECT_EQ(bytes.substr(0, std::string(kInriaHeader3).size()), kInriaHeader3);
}

TEST(SplatPly3dgs, StoredValuesAreTheActivationInputs) {
  Gaussian g;
  g.position = {1, 2, 3};
  g.scale = {0.5f, 1, 2};
  g.rotation = Eigen::Quaternionf(0.5f, 0.5f, -0.5f, 0.5f);
  g.opacity = 0.25f;
  g.color = {0.5f, 1, 0};
  const fs::path path = test::scratch_dir("ply_values") / "one.ply";
  write_3dgs_ply(path, {g});
  const std::string bytes = read_bytes(path);
  std::vector<float> v(62);
  std::memcpy(v.data(), bytes.data() + bytes.size() - 248, 248);
  EXPECT_EQ(v[0], 1.0f);
  EXPECT_EQ(v[2], 3.0f);
  EXPECT_EQ(v[3], 0.0f);  // normals
  EXPECT_FLOAT_EQ(v[6], 0.0f);
  EXPECT_FLOAT_EQ(v[7], 0.5f / kShC0);
  EXPECT_FLOAT_EQ(v[8], -0.5f / kShC0);
  for (int i = 9; i < 54; ++i) EXPECT_EQ(v[i], 0.0f);
  EXPECT_FLOAT_EQ(v[54], std::log(0.25f / 0.75f));  // logit
  EXPECT_FLOAT_EQ(v[55], std::log(0.5f));
  EXPECT_FLOAT_EQ(v[57], std::log(2.0f));
  EXPECT_EQ(v[58], 0.5f);   // w first
  EXPECT_EQ(v[60], -0.5f);  // y
}

TEST(SplatPly3dgs, RoundTripWithinFloatPrecision) {
  const std::vector<Gaussian> in = random_gaussians(40000, 2);  // more than one write chunk
  const fs::path path = test::scratch_dir("ply_round_trip") / "splats.ply";
  write_3dgs_ply(path, in);
  const Ply3dgs out = read_3dgs_ply(path);
  ASSERT_EQ(out.gaussians.size(), in.size());
  EXPECT_EQ(out.sh.degree, 3);
  EXPECT_EQ(out.sh.coefficients, std::vector<float>(in.size() * 45, 0.0f));
  // Bounds: positions bit-exact; colour, opacity and scale go through (c-0.5)/C0, logit and log in
  // float: |colour| and |opacity| error <= 1e-6, scale relative error <= 1e-6; rotation <= 1e-6.
  for (size_t i = 0; i < in.size(); ++i) {
    const Gaussian &a = in[i], &b = out.gaussians[i];
    ASSERT_EQ(a.position, b.position);
    ASSERT_LE((a.color - b.color).cwiseAbs().maxCoeff(), 1e-6f);
    ASSERT_NEAR(a.opacity, b.opacity, 1e-6f);
    ASSERT_LE((a.scale - b.scale).cwiseQuotient(a.scale).cwiseAbs().maxCoeff(), 1e-6f);
    ASSERT_LE((a.rotation.coeffs() - b.rotation.coeffs()).cwiseAbs().maxCoeff(), 1e-6f);
  }
}

TEST(SplatPly3dgs, ShDegreesRoundTripTheirCoefficients) {
  const std::vector<Gaussian> in = random_gaussians(5, 3);
  const fs::path dir = test::scratch_dir("ply_sh");
  for (int degree : {0, 1, 2, 3}) {
    std::vector<float> rest(in.size() * static_cast<size_t>(sh_rest_per_gaussian(degree)));
    for (size_t i = 0; i < rest.size(); ++i) rest[i] = 0.01f * static_cast<float>(i);
    const fs::path path = dir / ("degree" + std::to_string(degree) + ".ply");
    write_3dgs_ply(path, in, degree, &rest);
    EXPECT_EQ(fs::file_size(path), inria_ply_header(in.size(), degree).size() + in.size() * 4 * (17 + rest.size() / in.size()));
    const Ply3dgs out = read_3dgs_ply(path);
    EXPECT_EQ(out.sh.degree, degree);
    EXPECT_EQ(out.sh.coefficients, rest);
  }
  EXPECT_EQ(inria_ply_header(1, 0).find("f_rest"), std::string::npos);
  EXPECT_THROW(inria_ply_header(1, 4), Error);
  std::vector<float> wrong(7);
  EXPECT_THROW(write_3dgs_ply(dir / "wrong.ply", in, 1, &wrong), Error);
  EXPECT_FALSE(fs::exists(dir / "wrong.ply"));
}

TEST(SplatPly3dgs, ReaderFindsPropertiesByNameAndSortsRest) {
  // Another writer's order: rot first, f_rest numbered out of order, an extra property.
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment other tool\nelement vertex 1\n";
  std::vector<std::pair<std::string, float>> props = {
      {"rot_0", 1}, {"rot_1", 0}, {"rot_2", 0}, {"rot_3", 0}, {"x", 4}, {"y", 5}, {"z", 6}, {"extra", 9},
      {"f_dc_0", 0}, {"f_dc_1", 0}, {"f_dc_2", 0}, {"opacity", 0}, {"scale_0", 0}, {"scale_1", 0}, {"scale_2", 0}};
  for (int i = 8; i >= 0; --i) props.push_back({"f_rest_" + std::to_string(i), static_cast<float>(i)});
  for (const auto& [name, value] : props) header += "property float " + name + "\n";
  header += "end_header\n";
  std::string bytes = header;
  for (const auto& [name, value] : props) bytes.append(reinterpret_cast<const char*>(&value), 4);
  const fs::path path = test::scratch_dir("ply_foreign") / "foreign.ply";
  std::ofstream(path, std::ios::binary) << bytes;
  const Ply3dgs out = read_3dgs_ply(path);
  ASSERT_EQ(out.gaussians.size(), 1u);
  EXPECT_EQ(out.gaussians[0].position, Eigen::Vector3f(4, 5, 6));
  EXPECT_FLOAT_EQ(out.gaussians[0].opacity, 0.5f);
  EXPECT_FLOAT_EQ(out.gaussians[0].scale.x(), 1.0f);
  EXPECT_EQ(out.sh.degree, 1);
  EXPECT_EQ(out.sh.coefficients, (std::vector<float>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

// Writes BYTES to a scratch file and returns the reader's error message ("" when it read fine).
std::string read_error(const std::string& name, const std::string& bytes) {
  const fs::path path = test::scratch_dir("ply_bad_" + name) / (name + ".ply");
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_3dgs_ply(path);
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << "error does not name the file: " << message;
    return message;
  }
  return "";
}

TEST(SplatPly3dgs, BadFilesGiveNamedErrors) {
  EXPECT_THROW(read_3dgs_ply("/nonexistent/splats.ply"), Error);
  const std::string good_header = inria_ply_header(2);
  EXPECT_NE(read_error("empty", "").find("not a PLY"), std::string::npos);
  EXPECT_NE(read_error("splat", std::string(64, '\x01')).find("not a PLY"), std::string::npos);
  EXPECT_NE(read_error("no_end", "ply\nformat binary_little_endian 1.0\nelement vertex 1\n").find("end_header"),
            std::string::npos);
  EXPECT_NE(read_error("truncated", good_header + std::string(248 + 10, '\0')).find("truncated"), std::string::npos);
  std::string huge = good_header;
  huge.replace(huge.find("vertex 2"), 8, "vertex 99999999999999999");  // count * record size overflows 64 bits
  EXPECT_NE(read_error("huge", huge + std::string(2 * 248, '\0')).find("truncated"), std::string::npos);
  std::string ascii = good_header;
  ascii.replace(ascii.find("binary_little_endian"), 20, "ascii");
  EXPECT_NE(read_error("ascii", ascii).find("binary_little_endian"), std::string::npos);
  std::string no_opacity = good_header;
  no_opacity.replace(no_opacity.find("opacity"), 7, "opaque!");
  EXPECT_NE(read_error("no_opacity", no_opacity + std::string(2 * 248, '\0')).find("'opacity' is missing"),
            std::string::npos);
  std::string uchar_colour = good_header;
  uchar_colour.replace(uchar_colour.find("float x"), 7, "uchar x");
  EXPECT_NE(read_error("uchar", uchar_colour).find("only float"), std::string::npos);
  std::string rest_gap = good_header;
  rest_gap.replace(rest_gap.find("f_rest_44"), 9, "f_rest_99");
  EXPECT_NE(read_error("rest_gap", rest_gap + std::string(2 * 248, '\0')).find("f_rest"), std::string::npos);
}

TEST(SplatPly3dgs, FailedWriteLeavesNoFile) {
  const fs::path dir = test::scratch_dir("ply_failed_write");
  EXPECT_THROW(write_3dgs_ply(dir / "missing_folder" / "splats.ply", random_gaussians(2, 4)), Error);
  EXPECT_FALSE(fs::exists(dir / "missing_folder"));
  // The target is a folder: the rename at the end fails after the data was written.
  fs::create_directory(dir / "taken.ply");
  try {
    write_3dgs_ply(dir / "taken.ply", random_gaussians(2, 4));
    ADD_FAILURE() << "writing over a folder succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("taken.ply"), std::string::npos) << e.what();
  }
  size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // only the folder: no temporary file left behind
}

}  // namespace
}  // namespace lfg::splat
