// The level-of-detail set: lod-meta.json's tree and counts agree with the SOG units on disk, level 0
// is every splat, and each coarser level keeps the scene's mass where it was.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "recon/file_read.h"
#include "splat/lod_set.h"
#include "splat/sog_file.h"
#include "tests/common/test_support.h"
#include "tests/splat/random_gaussians.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

TEST(SplatLodSet, MergingAVoxelMatchesTheMomentsOfItsSplats) {
  Gaussian a, b;
  a.position = {0.1f, 0.1f, 0.1f};
  b.position = {0.3f, 0.1f, 0.1f};
  a.scale = b.scale = Eigen::Vector3f::Constant(0.05f);
  a.opacity = b.opacity = 0.5f;
  a.color = {1, 0, 0};
  b.color = {0, 0, 1};
  const std::vector<Gaussian> merged = merge_in_voxels({a, b}, 1.0f);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_TRUE(merged[0].position.isApprox(Eigen::Vector3f(0.2f, 0.1f, 0.1f), 1e-5f));
  EXPECT_TRUE(merged[0].color.isApprox(Eigen::Vector3f(0.5f, 0, 0.5f), 1e-5f));
  // Along x: variance 0.05^2 + 0.1^2 (the two centres 0.1 either side); across: 0.05^2.
  Eigen::Vector3f s = merged[0].scale;
  std::sort(s.data(), s.data() + 3);
  EXPECT_NEAR(s[2], std::sqrt(0.05f * 0.05f + 0.01f), 1e-4f);
  EXPECT_NEAR(s[0], 0.05f, 1e-4f);
  EXPECT_NEAR(s[1], 0.05f, 1e-4f);
  EXPECT_EQ(merge_in_voxels({a, b}, 0.15f).size(), 2u);  // 0.1 and 0.3 fall in different voxels
}

TEST(SplatLodSet, MetaTreeAndUnitsAgree) {
  const std::vector<Gaussian> in = test::random_gaussians(20000, 8);
  const fs::path dir = test::scratch_dir("lod_set") / "splats_lod";
  LodOptions options;
  options.leaf_splats = 3000;
  options.unit_splats = 8000;
  const LodSummary summary = write_lod_set(dir, in, options);
  ASSERT_EQ(summary.counts.size(), 4u);
  EXPECT_EQ(summary.counts[0], in.size());
  for (size_t level = 1; level < summary.counts.size(); ++level)
    EXPECT_LE(summary.counts[level], summary.counts[level - 1] / 4) << level;

  const nlohmann::json meta = nlohmann::json::parse(read_text_file(dir / "lod-meta.json"));
  EXPECT_EQ(meta["version"], 1);
  EXPECT_EQ(meta["lodLevels"], 4);
  EXPECT_EQ(meta["counts"].get<std::vector<size_t>>(), summary.counts);
  const std::vector<std::string> filenames = meta["filenames"];
  EXPECT_EQ(filenames.size(), summary.files);
  // Every leaf's run lies within its unit, runs tile each unit exactly, and a node's bound holds
  // its children's.
  std::map<size_t, std::vector<std::pair<size_t, size_t>>> runs;  // file -> (offset, count)
  std::vector<size_t> per_level(4, 0);
  std::function<void(const nlohmann::json&)> visit = [&](const nlohmann::json& node) {
    const std::vector<float> lo = node["bound"]["min"], hi = node["bound"]["max"];
    if (node.contains("children")) {
      ASSERT_EQ(node["children"].size(), 2u);
      for (const auto& child : node["children"]) {
        for (int a = 0; a < 3; ++a) {
          EXPECT_LE(lo[a], child["bound"]["min"][a].get<float>());
          EXPECT_GE(hi[a], child["bound"]["max"][a].get<float>());
        }
        visit(child);
      }
      return;
    }
    for (const auto& [level, ref] : node["lods"].items()) {
      runs[ref["file"]].push_back({ref["offset"], ref["count"]});
      per_level[std::stoul(level)] += ref["count"].get<size_t>();
      EXPECT_EQ(filenames[ref["file"].get<size_t>()].substr(0, level.size() + 1), level + "_");
    }
  };
  visit(meta["tree"]);
  EXPECT_EQ(per_level, summary.counts);
  size_t level0 = 0;
  for (auto& [file, list] : runs) {
    std::sort(list.begin(), list.end());
    size_t next = 0;
    for (const auto& [offset, count] : list) {
      EXPECT_EQ(offset, next) << filenames[file];
      next = offset + count;
    }
    const std::vector<Gaussian> unit = read_sog(dir / filenames[file]);
    EXPECT_EQ(unit.size(), next) << filenames[file];
    if (filenames[file][0] == '0') level0 += unit.size();
  }
  EXPECT_EQ(level0, in.size());
  EXPECT_GT(runs.size(), 3u);  // level 0 alone needs 3 units of at most 8000 + a leaf
}

}  // namespace
}  // namespace lfg::splat
