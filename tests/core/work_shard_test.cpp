#include "core/work_shard.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace zsm {
namespace {

std::vector<std::string> names(int n, const std::string& prefix = "cmu") {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(prefix + std::to_string(1000000 + i));
  return out;
}

TEST(WorkShard, EveryItemIsInExactlyOneShardAndTheShardsAreBalanced) {
  const auto items = names(3000);
  for (const std::size_t n : {1u, 2u, 3u, 7u}) {
    std::vector<std::size_t> sizes(n, 0);
    for (const auto& item : items) {
      std::size_t owners = 0;
      for (std::size_t i = 0; i < n; ++i) owners += WorkShard{i, n}.owns(item);
      EXPECT_EQ(owners, 1u) << item << " of " << n;
      ++sizes[shard_of(item, n)];
    }
    for (const auto size : sizes) {  // a hash, so roughly even: within 20 % of the mean
      EXPECT_GT(size, items.size() / n * 8 / 10) << n;
      EXPECT_LT(size, items.size() / n * 12 / 10) << n;
    }
  }
}

TEST(WorkShard, TheShardOfANameIsFixedNotItsPositionNorThisBuildsHash) {
  // Pinned: the partition is the same on every machine and in every release (XXH3-64 of the name,
  // not std::hash); changing it would split the shards of a half-done run differently.
  EXPECT_EQ(shard_of("cmu0000000001", 3), 1u);
  EXPECT_EQ(shard_of("oliver/interview.mp4", 7), 1u);
  EXPECT_EQ(shard_of("", 5), 3u);
  // Not the position in a list: consecutive names land in different shards.
  std::set<std::size_t> first_ten;
  for (const auto& item : names(10)) first_ten.insert(shard_of(item, 4));
  EXPECT_GT(first_ten.size(), 1u);
  EXPECT_THROW(shard_of("x", 0), Error);
}

TEST(WorkShard, ParsesIOverNAndRefusesEveryBadValue) {
  const auto s = parse_work_shard("2/5", {});
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(s.label(), "2/5");
  EXPECT_TRUE(parse_work_shard("0/1", {}).whole());
  for (const char* bad : {"", "3", "3/3", "4/3", "0/0", "-1/3", "1/-3", "a/3", "1/b", "1/3x", " 1/3", "1/ 3", "1//3",
                          "99999999999/99999999999", "1/3/4", "slurmy"}) {
    try {
      parse_work_shard(bad, {});
      ADD_FAILURE() << "accepted --shard \"" << bad << "\"";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    }
  }
  try {
    parse_work_shard("3/3", {});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0..2"), std::string::npos) << e.what();
  }
}

TEST(WorkShard, SlurmArrayEnvironmentIsReadOnlyWhenAskedFor) {
  using Env = std::map<std::string, std::string>;
  const auto s = parse_work_shard("slurm", Env{{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
  EXPECT_EQ(s.label(), "2/3");
  // --array=1-3: task ids 1..3 are shards 0..2.
  EXPECT_EQ(parse_work_shard("slurm", Env{{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"},
                                          {"SLURM_ARRAY_TASK_MIN", "1"}})
                .label(),
            "2/3");
  // An explicit I/N wins over the environment.
  EXPECT_EQ(parse_work_shard("1/2", Env{{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}).label(), "1/2");
  const std::vector<std::pair<Env, std::string>> bad = {
      {Env{}, "not both set"},
      {Env{{"SLURM_ARRAY_TASK_ID", "1"}}, "not both set"},
      {Env{{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}, "SLURM_ARRAY_TASK_ID=\"x\""},
      {Env{{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "0"}}, "SLURM_ARRAY_TASK_COUNT=\"0\""},
      {Env{{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}, "--array=0-2"},  // --array=0-4:2 style
      {Env{{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}}, "not shard"},
      {Env{{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "?"}}, "SLURM_ARRAY_TASK_MIN"},
  };
  for (const auto& [env, expected] : bad) {
    try {
      parse_work_shard("slurm", env);
      ADD_FAILURE() << "accepted " << expected;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// What a merge needs of its inputs: one partition, each shard once, none missing, in any order.
TEST(WorkShard, AWholePartitionIsEveryShardOfOneCountOnce) {
  const auto message = [](const std::vector<std::pair<std::string, WorkShard>>& files) -> std::string {
    try {
      require_whole_partition(files, "style build");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({{"c", {2, 3}}, {"a", {0, 3}}, {"b", {1, 3}}}), "");
  EXPECT_EQ(message({{"a", {0, 1}}}), "");
  const auto missing = message({{"a", {0, 3}}, {"c", {2, 3}}});
  EXPECT_NE(missing.find("a: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("shard(s) 1 of that style build are not among the 2 files given"), std::string::npos) << missing;
  const auto twice = message({{"a", {0, 2}}, {"b", {1, 2}}, {"copy", {1, 2}}});
  EXPECT_NE(twice.find("copy: is shard 1/2, which b is too"), std::string::npos) << twice;
  const auto other = message({{"a", {0, 2}}, {"b", {1, 3}}});
  EXPECT_NE(other.find("b: "), std::string::npos) << other;
  EXPECT_NE(other.find("shard count is 3, theirs 2"), std::string::npos) << other;
  EXPECT_NE(other.find("`style build --shard I/N`"), std::string::npos) << other;
}

}  // namespace
}  // namespace zsm
