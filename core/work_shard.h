#pragma once
// A shard of a batch job: `--shard I/N` runs the I-th of N disjoint parts of the work, so that N
// processes (a Slurm array, scripts/slurm/) cover a corpus between them. An item (an interval, a
// pair) belongs to shard hash(name) mod N: a function of its own stable name only, never of its
// position in a listing, so adding items to a corpus never moves the others to another shard, and
// every run on any machine makes the same partition.
//
// Where the shard comes from, in this order:
//   1. `--shard I/N` on the command line;
//   2. `--shard slurm`: Slurm's array environment, I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN
//      (0 when MIN is unset) and N = SLURM_ARRAY_TASK_COUNT, so `sbatch --array=0-(N-1)` (or
//      1-N) gives shards 0..N-1;
//   3. no --shard: the whole work (shard 0/1), also inside an array task: the environment is
//      read only when asked for, so an array job that runs unrelated work per task does not
//      silently get a fraction of each.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace zsm {

struct WorkShard {
  std::size_t index = 0;  // I, 0-based
  std::size_t count = 1;  // N >= 1
  bool whole() const { return count == 1; }
  // Whether the item named `stable_name` is this shard's.
  bool owns(const std::string& stable_name) const;
  std::string label() const;  // "I/N"
};

// Which of `count` shards the item named `stable_name` belongs to (XXH3-64 of the name mod count).
std::size_t shard_of(const std::string& stable_name, std::size_t count);

// The value of `--shard`: "I/N" (0 <= I < N), or "slurm" (read from `environment`, the process'
// environment as name -> value). Error (the message names the flag or variable, the value and the
// rule) for anything else: junk, N = 0, I >= N, a number past 2^32, missing Slurm variables.
WorkShard parse_work_shard(const std::string& value, const std::map<std::string, std::string>& environment);
// Checks that `files` (a path and the shard its run recorded, in the order given) are the whole of
// one partition, as a merge needs them: all of one count, each index once, none missing. Throws
// InputError naming the offending file; `run` names the sharded command in messages ("ingest",
// "style build").
void require_whole_partition(const std::vector<std::pair<std::string, WorkShard>>& files, const std::string& run);

// Slurm's array variables of this process' environment (SLURM_ARRAY_TASK_*), for parse_work_shard.
std::map<std::string, std::string> slurm_array_environment();

}  // namespace zsm
