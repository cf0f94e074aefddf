#include "core/work_shard.h"

#include <xxhash.h>

#include <charconv>
#include <cstdlib>

#include "core/error.h"

namespace zsm {
namespace {

constexpr std::size_t kMaxShards = std::size_t{1} << 32;

// A decimal number without sign, spaces or trailing text, below kMaxShards.
bool parse_count(const std::string& text, std::size_t& out) {
  if (text.empty()) return false;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v >= kMaxShards) return false;
  out = static_cast<std::size_t>(v);
  return true;
}

const std::string* find(const std::map<std::string, std::string>& env, const char* name) {
  const auto it = env.find(name);
  return it == env.end() ? nullptr : &it->second;
}

WorkShard shard_from_slurm(const std::map<std::string, std::string>& env) {
  const auto* id = find(env, "SLURM_ARRAY_TASK_ID");
  const auto* count = find(env, "SLURM_ARRAY_TASK_COUNT");
  if (!id || !count)
    throw Error("--shard slurm: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not both set (this is not a task of "
                "a Slurm job array: submit with `sbatch --array=0-(N-1)`, or pass --shard I/N)");
  std::size_t task = 0, n = 0, min = 0;
  if (!parse_count(*id, task)) throw Error("--shard slurm: SLURM_ARRAY_TASK_ID=\"" + *id + "\" is not a task number");
  if (!parse_count(*count, n) || n == 0)
    throw Error("--shard slurm: SLURM_ARRAY_TASK_COUNT=\"" + *count + "\" is not a positive number of tasks");
  if (const auto* m = find(env, "SLURM_ARRAY_TASK_MIN"); m && !parse_count(*m, min))
    throw Error("--shard slurm: SLURM_ARRAY_TASK_MIN=\"" + *m + "\" is not a task number");
  if (task < min || task - min >= n)
    throw Error("--shard slurm: task " + *id + " of an array of " + *count + " tasks starting at " + std::to_string(min) +
                " is not shard 0.." + std::to_string(n - 1) +
                " (the array must be contiguous, e.g. --array=0-" + std::to_string(n - 1) + ", without a step)");
  return {task - min, n};
}

}  // namespace

std::size_t shard_of(const std::string& stable_name, std::size_t count) {
  if (count == 0) throw Error("shard count must be at least 1");
  return static_cast<std::size_t>(XXH3_64bits(stable_name.data(), stable_name.size()) % count);
}

bool WorkShard::owns(const std::string& stable_name) const { return whole() || shard_of(stable_name, count) == index; }

std::string WorkShard::label() const { return std::to_string(index) + "/" + std::to_string(count); }

WorkShard parse_work_shard(const std::string& value, const std::map<std::string, std::string>& environment) {
  if (value == "slurm") return shard_from_slurm(environment);
  const auto slash = value.find('/');
  std::size_t index = 0, count = 0;
  if (slash == std::string::npos || !parse_count(value.substr(0, slash), index) ||
      !parse_count(value.substr(slash + 1), count))
    throw Error("--shard \"" + value + "\": expected I/N (shard I of N, 0 <= I < N, e.g. 0/4) or \"slurm\"");
  if (count == 0) throw Error("--shard \"" + value + "\": the number of shards N must be at least 1");
  if (index >= count)
    throw Error("--shard \"" + value + "\": shard I must be below N (shards are numbered 0.." +
                std::to_string(count - 1) + ")");
  return {index, count};
}

std::map<std::string, std::string> slurm_array_environment() {
  std::map<std::string, std::string> env;
  for (const char* name : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN"})
    if (const char* v = std::getenv(name)) env[name] = v;
  return env;
}

void require_whole_partition(const std::vector<std::pair<std::string, WorkShard>>& files, const std::string& run) {
  if (files.empty()) return;
  const auto& [first_path, first] = files.front();
  std::map<std::size_t, const std::string*> by_index;
  for (const auto& [path, shard] : files) {
    if (shard.count != first.count)
      throw InputError(path, "is shard " + shard.label() + " of another partition than " + first_path + ": its shard count is " +
                                 std::to_string(shard.count) + ", theirs " + std::to_string(first.count) +
                                 "; merge only the shards of one `" + run + " --shard I/N` run");
    const auto [it, inserted] = by_index.emplace(shard.index, &path);
    if (!inserted) throw InputError(path, "is shard " + shard.label() + ", which " + *it->second + " is too: each shard is merged once");
  }
  std::string missing;
  for (std::size_t i = 0; i < first.count; ++i)
    if (!by_index.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw InputError(first_path, "is shard " + first.label() + ", but shard(s) " + missing + " of that " + run +
                                     " are not among the " + std::to_string(files.size()) + " files given; merge all " +
                                     std::to_string(first.count) + " shards");
}

}  // namespace zsm
