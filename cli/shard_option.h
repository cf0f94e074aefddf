#pragma once
// `--shard I/N|slurm` of the batch commands (ingest, synthesize --pairs): the flag and what it
// resolves to (core/work_shard.h).
#include <optional>
#include <string>

#include "core/work_shard.h"

namespace CLI {
class App;
}

namespace zsm::cli {

void add_shard_option(CLI::App& command, std::string& value);

// The shard of `value` (empty: the whole work, with a warning when this process is a task of a
// Slurm array, whose other tasks would then repeat the same work), or nullopt after logging why
// the value is not a shard (a usage error).
std::optional<WorkShard> resolve_shard_option(const std::string& value, const std::string& command);

}  // namespace zsm::cli
