// What the tools others use read from our files: @playcanvas/splat-transform reads the SPZ, SOG and
// LOD files back to PLY and Khronos' gltf-validator checks the glTF. Neither is a dependency: set
// LFG_NPM_TOOLS to a folder where `npm install @playcanvas/splat-transform gltf-validator` ran
// (outside the checkout); without it, or without node, the test skips and says so.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recon/file_read.h"
#include "splat/gltf_splats.h"
#include "splat/lod_set.h"
#include "splat/ply_3dgs.h"
#include "splat/sog_file.h"
#include "splat/spz_file.h"
#include "tests/common/test_support.h"
#include "tests/splat/random_gaussians.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

// The largest distance from a read-back centre to the nearest original one, over the scene's radius
// (the largest |centre|), with the SPZ axes of splat-transform 2 (y and z negated) when TURNED.
double worst_error(const std::vector<Gaussian>& original, const std::vector<Gaussian>& back, bool turned) {
  double radius = 0, worst = 0;
  for (const Gaussian& g : original) radius = std::max(radius, static_cast<double>(g.position.norm()));
  for (Gaussian b : back) {
    if (turned) b.position = {b.position.x(), -b.position.y(), -b.position.z()};
    double best = INFINITY;
    for (const Gaussian& g : original) best = std::min(best, static_cast<double>((g.position - b.position).norm()));
    worst = std::max(worst, best);
  }
  return worst / radius;
}

TEST(SplatNpmReadback, SplatTransformReadsOurFilesAndGltfValidatorFindsOnlyTheNamesItPredates) {
  const char* tools = std::getenv("LFG_NPM_TOOLS");
  if (!tools) GTEST_SKIP() << "set LFG_NPM_TOOLS to a folder with npm's @playcanvas/splat-transform and gltf-validator";
  const fs::path bin = fs::path(tools) / "node_modules" / ".bin" / "splat-transform";
  if (!fs::exists(bin) || test::run_command("node --version") != 0)
    GTEST_SKIP() << "no node, or no splat-transform under " << tools;
  const nlohmann::json package =
      nlohmann::json::parse(read_text_file(fs::path(tools) / "node_modules/@playcanvas/splat-transform/package.json"));
  const int major = std::stoi(package["version"].get<std::string>());

  const std::vector<Gaussian> in = test::random_gaussians(2000, 9);
  const fs::path dir = test::scratch_dir("npm_readback");
  write_spz(dir / "s.spz", in);
  write_sog(dir / "s.sog", in);
  LodOptions lod;
  lod.leaf_splats = 500;
  lod.unit_splats = 800;
  write_lod_set(dir / "lod", in, lod);
  const auto read_back = [&](const fs::path& file) {
    const fs::path out = dir / (file.parent_path().filename().string() + "_" + file.filename().string() + ".ply");
    std::string output;
    EXPECT_EQ(test::run_command(bin.string() + " -q -w " + file.string() + " " + out.string(), &output), 0) << output;
    return read_3dgs_ply(out).gaussians;
  };
  // splat-transform 2 turns SPZ files into its PLY axes; 3 reads them as stored (splat/spz_file.h).
  const std::vector<Gaussian> spz = read_back(dir / "s.spz");
  EXPECT_EQ(spz.size(), in.size());
  EXPECT_LT(worst_error(in, spz, major < 3), 1e-3);
  const std::vector<Gaussian> sog = read_back(dir / "s.sog");
  EXPECT_EQ(sog.size(), in.size());
  EXPECT_LT(worst_error(in, sog, false), 1e-3);
  size_t level0 = 0;
  for (const auto& unit : fs::directory_iterator(dir / "lod"))
    if (unit.is_directory() && unit.path().filename().string().rfind("0_", 0) == 0) {
      const std::vector<Gaussian> back = read_back(unit.path() / "meta.json");
      EXPECT_LT(worst_error(in, back, false), 1e-3) << unit.path();
      level0 += back.size();
    }
  EXPECT_EQ(level0, in.size());

  write_gltf_splats(dir / "s.glb", in);
  const std::string script =
      "const v=require('gltf-validator');v.validateBytes(new Uint8Array(require('fs').readFileSync(process.argv[1])))"
      ".then(r=>{const m=r.issues.messages.filter(x=>x.severity===0);console.log(JSON.stringify(m.map(x=>x.code)));})";
  std::string output;
  ASSERT_EQ(test::run_command("cd " + std::string(tools) + " && node -e \"" + script + "\" " + (dir / "s.glb").string(), &output), 0)
      << output;
  // Only the four extension-prefixed attribute names, which this validator predates (glTF-Validator#252).
  EXPECT_EQ(nlohmann::json::parse(output), nlohmann::json(std::vector<std::string>(4, "MESH_PRIMITIVE_INVALID_ATTRIBUTE")))
      << output;
}

}  // namespace
}  // namespace lfg::splat
