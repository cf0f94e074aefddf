#include "cli/shard_option.h"

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "core/log.h"

namespace zsm::cli {

void add_shard_option(CLI::App& command, std::string& value) {
  command.add_option("--shard", value,
                     "Do only shard I of N of the work (I/N, 0 <= I < N; items are assigned by a hash of their name, "
                     "so the partition does not change when items are added), or \"slurm\": I and N from the Slurm "
                     "array task (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT). Without it: "
                     "all of the work, also inside an array task")
      // Checked while parsing, so that a bad value is a usage error like any other (exit 2, and
      // {"ok": false, ...} with --json), before any work starts.
      ->check(CLI::Validator(
          [](const std::string& text) {
            try {
              parse_work_shard(text, slurm_array_environment());
              return std::string();
            } catch (const Error& e) {
              // CLI11 puts "--shard: " before it: the message's own "--shard " would say it twice.
              const std::string why = e.what();
              return why.rfind("--shard ", 0) == 0 ? why.substr(8) : why;
            }
          },
          "", ""));
}

std::optional<WorkShard> resolve_shard_option(const std::string& value, const std::string& command) {
  const auto env = slurm_array_environment();
  if (value.empty()) {
    if (const auto it = env.find("SLURM_ARRAY_TASK_COUNT"); it != env.end() && it->second != "1")
      log_warn(command + ": this is a task of a Slurm array of " + it->second +
               " tasks but --shard is not given, so it does all of the work; pass --shard slurm to do this task's share");
    return WorkShard{};
  }
  try {
    return parse_work_shard(value, env);
  } catch (const Error& e) {
    log_error(command + ": " + e.what());
    return std::nullopt;
  }
}

}  // namespace zsm::cli
