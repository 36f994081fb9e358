// recon/batch/shard.h: --shard I/N and the schedulers' environment, and that shards partition a manifest.
#include <gtest/gtest.h>

#include <map>

#include "recon/batch/shard.h"
#include "recon/error.h"

using namespace lfg;
using namespace lfg::batch;

namespace {

EnvironmentLookup table(std::map<std::string, std::string> values) {
  return [values](const std::string& name) -> std::optional<std::string> {
    const auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

std::string error_of(const std::optional<std::string>& flag, int shards, std::map<std::string, std::string> env) {
  try {
    detect_shard(flag, shards, table(std::move(env)));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(BatchShard, FlagWinsOverTheEnvironment) {
  const Shard s = detect_shard("2/5", 0, table({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}));
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.source, "--shard");
}

TEST(BatchShard, SlurmArrayCountsFromItsMinimum) {
  Shard s = detect_shard(std::nullopt, 0, table({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.source, "slurm");
  s = detect_shard(std::nullopt, 0, table({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                                 {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_STEP", "1"}}));  // --array=1-4
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
}

TEST(BatchShard, KubernetesIndexNeedsTheShardCount) {
  const Shard s = detect_shard(std::nullopt, 3, table({{"JOB_COMPLETION_INDEX", "1"}}));
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.source, "kubernetes");
  EXPECT_NE(error_of(std::nullopt, 0, {{"JOB_COMPLETION_INDEX", "1"}}).find("give --shards N"), std::string::npos);
  EXPECT_NE(error_of(std::nullopt, 3, {{"JOB_COMPLETION_INDEX", "3"}}).find("not below the number of shards 3"), std::string::npos);
}

TEST(BatchShard, NoneMeansTheWholeManifest) {
  const Shard s = detect_shard(std::nullopt, 0, table({}));
  EXPECT_EQ(s.index, 0);
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.source, "none");
  EXPECT_EQ(shard_positions(3, s), (std::vector<size_t>{0, 1, 2}));
}

TEST(BatchShard, MalformedValuesAreNamed) {
  EXPECT_NE(error_of("3", 0, {}).find("not I/N"), std::string::npos);
  EXPECT_NE(error_of("4/4", 0, {}).find("not below"), std::string::npos);
  EXPECT_NE(error_of("-1/4", 0, {}).find("not a whole number"), std::string::npos);
  EXPECT_NE(error_of("0/0", 0, {}).find("at least 1"), std::string::npos);
  EXPECT_NE(error_of("0/2", 2, {}).find("--shard I/N already says N"), std::string::npos);
  EXPECT_NE(error_of(std::nullopt, 2, {}).find("needs JOB_COMPLETION_INDEX"), std::string::npos);
  EXPECT_NE(error_of(std::nullopt, 0, {{"SLURM_ARRAY_TASK_ID", "1"}}).find("SLURM_ARRAY_TASK_COUNT is not"), std::string::npos);
  EXPECT_NE(error_of(std::nullopt, 0, {{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}).find("SLURM_ARRAY_TASK_ID is 'x'"),
            std::string::npos);
  EXPECT_NE(error_of(std::nullopt, 0, {{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_STEP", "2"}})
                .find("contiguous array"),
            std::string::npos);
}

// Every clip in exactly one shard, for manifests shorter and longer than the shard count.
TEST(BatchShard, UnionOfAllShardsIsEveryClipOnce) {
  for (size_t clips : {0u, 1u, 5u, 6u, 17u})
    for (int count = 1; count <= 7; ++count) {
      std::vector<int> seen(clips, 0);
      for (int index = 0; index < count; ++index)
        for (size_t p : shard_positions(clips, parse_shard(std::to_string(index) + "/" + std::to_string(count)))) {
          ASSERT_LT(p, clips);
          ++seen[p];
        }
      EXPECT_EQ(seen, std::vector<int>(clips, 1)) << clips << " clips in " << count << " shards";
    }
  EXPECT_EQ(shard_positions(7, parse_shard("1/3")), (std::vector<size_t>{1, 4}));
}

// Issue 32: these ran the whole manifest, or exited 1 instead of the usage status 2 (UsageError).
TEST(BatchShard, EmptyFlagsAndHalfSetSchedulersAreUsageErrors) {
  auto usage = [](const std::optional<std::string>& flag, int shards, std::map<std::string, std::string> env) {
    try {
      detect_shard(flag, shards, table(std::move(env)));
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no usage error");
  };
  EXPECT_NE(usage(std::string(), 0, {}).find("--shard '' is not I/N"), std::string::npos);
  EXPECT_NE(usage(std::nullopt, 0, {{"SLURM_ARRAY_TASK_COUNT", "4"}}).find("SLURM_ARRAY_TASK_ID is not"), std::string::npos);
  EXPECT_NE(usage(std::nullopt, 0, {{"SLURM_ARRAY_TASK_ID", "1"}}).find("SLURM_ARRAY_TASK_COUNT is not"), std::string::npos);
  EXPECT_NE(usage(std::nullopt, 4, {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}})
                .find("--shards 4 is for Kubernetes"),
            std::string::npos);
  EXPECT_NE(usage(std::nullopt, 0, {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}, {"JOB_COMPLETION_INDEX", "0"}})
                .find("which scheduler"),
            std::string::npos);
  EXPECT_EQ(usage(std::string("1/2"), 0, {{"JOB_COMPLETION_INDEX", "0"}}), "no usage error");  // the flag wins, warned
}
