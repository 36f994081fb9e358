#include "splat/lod_set.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <unordered_map>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "splat/morton_order.h"
#include "splat/sog_file.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

Eigen::Matrix3d covariance(const Gaussian& g) {
  const Eigen::Matrix3d r = g.rotation.normalized().toRotationMatrix().cast<double>();
  return r * g.scale.cast<double>().cwiseAbs2().asDiagonal() * r.transpose();
}

// A level: the finer one merged in voxels grown by sqrt(2) at a time until it holds at most TARGET
// splats (doubling overshot: on the highway a level came out at 1/17 of the one before, not 1/4).
std::vector<Gaussian> coarser_level(const std::vector<Gaussian>& finer, size_t target, float& voxel) {
  std::vector<Gaussian> out = merge_in_voxels(finer, voxel);
  for (int tries = 0; out.size() > target && tries < 60; ++tries) out = merge_in_voxels(finer, voxel *= static_cast<float>(M_SQRT2));
  return out;
}

float median_scale(const std::vector<Gaussian>& gaussians) {
  std::vector<float> s(gaussians.size());
  for (size_t i = 0; i < s.size(); ++i) s[i] = gaussians[i].scale.maxCoeff();
  if (s.empty()) return 1;
  std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
  return std::max(s[s.size() / 2], 1e-6f);
}

struct Item {
  int level;
  uint32_t index;
};

class Writer {
 public:
  Writer(const std::vector<std::vector<Gaussian>>& levels, const LodOptions& options) : levels_(levels), options_(options) {}

  // The tree over ITEMS[begin, end): split at the median of the widest axis while it holds too many.
  nlohmann::json build(std::vector<Item>& items, size_t begin, size_t end) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    for (size_t i = begin; i < end; ++i) {
      const Gaussian& g = at(items[i]);
      const Eigen::Vector3f reach = Eigen::Vector3f::Constant(3 * g.scale.maxCoeff());  // 3 sigma
      lo = lo.cwiseMin(g.position - reach);
      hi = hi.cwiseMax(g.position + reach);
    }
    nlohmann::json node = {{"bound", {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}}}};
    if (end - begin > options_.leaf_splats) {
      int axis = 0;
      (hi - lo).maxCoeff(&axis);
      const size_t mid = begin + (end - begin) / 2;
      std::nth_element(items.begin() + static_cast<std::ptrdiff_t>(begin), items.begin() + static_cast<std::ptrdiff_t>(mid),
                       items.begin() + static_cast<std::ptrdiff_t>(end),
                       [&](const Item& a, const Item& b) { return at(a).position[axis] < at(b).position[axis]; });
      node["children"] = {build(items, begin, mid), build(items, mid, end)};
      return node;
    }
    // A leaf: one run per level, appended to that level's current unit file.
    std::map<int, std::vector<uint32_t>> runs;
    for (size_t i = begin; i < end; ++i) runs[items[i].level].push_back(items[i].index);
    nlohmann::json lods = nlohmann::json::object();
    for (auto& [level, run] : runs) {
      sort_morton(run, levels_[level]);
      auto& files = units_[level];
      if (files.empty() || files.back().size() > options_.unit_splats) {
        files.emplace_back();
        filenames_.push_back(std::to_string(level) + "_" + std::to_string(files.size() - 1) + "/meta.json");
        file_index_[{level, files.size() - 1}] = filenames_.size() - 1;
      }
      lods[std::to_string(level)] = {{"file", file_index_[{level, files.size() - 1}]},
                                     {"offset", files.back().size()},
                                     {"count", run.size()}};
      files.back().insert(files.back().end(), run.begin(), run.end());
    }
    node["lods"] = lods;
    return node;
  }

  size_t write_units(const fs::path& dir) const {
    size_t files = 0;
    for (const auto& [level, units] : units_)
      for (size_t f = 0; f < units.size(); ++f, ++files)
        write_sog(dir / (std::to_string(level) + "_" + std::to_string(f)) / "meta.json", levels_[level], units[f]);
    return files;
  }

  const std::vector<std::string>& filenames() const { return filenames_; }

 private:
  const Gaussian& at(const Item& item) const { return levels_[item.level][item.index]; }

  const std::vector<std::vector<Gaussian>>& levels_;
  const LodOptions& options_;
  std::map<int, std::vector<std::vector<uint32_t>>> units_;  // per level, per unit file: the splats in order
  std::vector<std::string> filenames_;
  std::map<std::pair<int, size_t>, size_t> file_index_;
};

}  // namespace

std::vector<Gaussian> merge_in_voxels(const std::vector<Gaussian>& gaussians, float voxel) {
  struct Sum {
    double weight = 0, opacity2 = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero(), color = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // weighted sum of covariance + outer(position)
  };
  std::unordered_map<uint64_t, Sum> cells;
  std::vector<uint64_t> order;  // first-seen order, so the output does not depend on hashing
  for (const Gaussian& g : gaussians) {
    const Eigen::Vector3f c = (g.position / voxel).array().floor();
    const auto key_of = [](float v) { return static_cast<uint64_t>(static_cast<int64_t>(v) + (1 << 20)) & 0x1fffff; };
    const uint64_t key = key_of(c.x()) | (key_of(c.y()) << 21) | (key_of(c.z()) << 42);
    auto [it, fresh] = cells.try_emplace(key);
    if (fresh) order.push_back(key);
    Sum& s = it->second;
    const double w = std::max(g.opacity, 1e-4f);
    const Eigen::Vector3d p = g.position.cast<double>();
    s.weight += w;
    s.opacity2 += w * g.opacity;
    s.position += w * p;
    s.color += w * g.color.cast<double>();
    s.second += w * (covariance(g) + p * p.transpose());
  }
  std::vector<Gaussian> out;
  out.reserve(order.size());
  for (uint64_t key : order) {
    const Sum& s = cells[key];
    Gaussian g;
    const Eigen::Vector3d mean = s.position / s.weight;
    const Eigen::Matrix3d cov = s.second / s.weight - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
    Eigen::Matrix3d r = eigen.eigenvectors();
    if (r.determinant() < 0) r.col(2) = -r.col(2);  // a rotation, not a reflection
    g.position = mean.cast<float>();
    g.rotation = Eigen::Quaternionf(r.cast<float>()).normalized();
    g.scale = eigen.eigenvalues().cwiseMax(1e-12).cwiseSqrt().cast<float>();
    g.color = (s.color / s.weight).cast<float>();
    g.opacity = static_cast<float>(s.opacity2 / s.weight);  // weighted by opacity: the opaque ones dominate
    out.push_back(g);
  }
  return out;
}

std::vector<LodLevel> lod_levels(const std::vector<Gaussian>& gaussians, int count) {
  std::vector<LodLevel> levels = {{gaussians, 0}};
  float voxel = 2 * median_scale(gaussians);
  for (int level = 1; level < count && levels.back().splats.size() > 1; ++level) {
    std::vector<Gaussian> coarser = coarser_level(levels.back().splats, std::max<size_t>(1, levels.back().splats.size() / 4), voxel);
    levels.push_back({std::move(coarser), voxel});
  }
  return levels;
}

LodSummary write_lod_set(const fs::path& dir, const std::vector<Gaussian>& gaussians, const LodOptions& options) {
  ensure_writable_dir(dir);
  std::vector<std::vector<Gaussian>> levels;
  for (LodLevel& level : lod_levels(gaussians, options.levels)) levels.push_back(std::move(level.splats));
  std::vector<Item> items;
  for (size_t level = 0; level < levels.size(); ++level)
    for (uint32_t i = 0; i < levels[level].size(); ++i) items.push_back({static_cast<int>(level), i});
  Writer writer(levels, options);
  const nlohmann::json tree = writer.build(items, 0, items.size());
  LodSummary summary;
  for (const auto& level : levels) summary.counts.push_back(level.size());
  summary.files = writer.write_units(dir);
  const nlohmann::json meta = {{"version", 1},
                               {"asset", {{"generator", "lfg4d"}}},
                               {"count", std::accumulate(summary.counts.begin(), summary.counts.end(), size_t{0})},
                               {"counts", summary.counts},
                               {"lodLevels", levels.size()},
                               {"filenames", writer.filenames()},
                               {"tree", tree}};
  write_file_atomic(dir / "lod-meta.json", meta.dump());
  return summary;
}

}  // namespace lfg::splat
