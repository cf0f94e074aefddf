#include "model/data_parallel_launch.h"

#include <charconv>
#include <cstdlib>
#include <vector>

#include "core/error.h"

namespace zsm {

namespace {

struct Source {
  std::optional<int> value;
  std::string name;  // where it came from, for messages
};

std::optional<int> env_int(const std::function<const char*(const char*)>& getenv, const char* name) {
  const char* text = getenv(name);
  if (!text || !*text) return std::nullopt;
  int value = 0;
  const char* end = text + std::char_traits<char>::length(text);
  const auto [ptr, ec] = std::from_chars(text, end, value);
  if (ec != std::errc() || ptr != end) throw Error(std::string(name) + "=" + text + " is not an integer");
  return value;
}

// The flag, else the first variable of `names` that is set.
Source first_given(const std::optional<int>& flag, const std::string& flag_name, const std::function<const char*(const char*)>& getenv,
                   const std::vector<const char*>& names) {
  if (flag) return {flag, flag_name};
  for (const char* n : names)
    if (auto v = env_int(getenv, n)) return {v, n};
  return {std::nullopt, ""};
}

}  // namespace

DataParallelOptions resolve_data_parallel_options(const DataParallelFlags& flags, const std::function<const char*(const char*)>& getenv) {
  const bool in_srun_step = getenv("SLURM_PROCID") != nullptr;
  // Slurm's variables count only inside an srun step: a batch script's own shell has them too.
  const auto with_slurm = [&](std::vector<const char*> names, std::vector<const char*> slurm_names) {
    if (in_srun_step) names.insert(names.end(), slurm_names.begin(), slurm_names.end());
    return names;
  };
  const Source world = first_given(flags.world_size, "--world-size", getenv, with_slurm({"WORLD_SIZE"}, {"SLURM_STEP_NUM_TASKS", "SLURM_NTASKS"}));
  const Source rank = first_given(flags.rank, "--rank", getenv, with_slurm({"RANK"}, {"SLURM_PROCID"}));
  const Source local = first_given(flags.local_rank, "--local-rank", getenv, with_slurm({"LOCAL_RANK"}, {"SLURM_LOCALID"}));
  const Source port = first_given(flags.master_port, "--master-port", getenv, {"MASTER_PORT"});

  DataParallelOptions o;
  o.world_size = world.value.value_or(1);
  o.rank = rank.value.value_or(0);
  o.local_rank = local.value.value_or(0);
  o.master_port = port.value.value_or(29500);
  o.timeout = std::chrono::seconds(flags.timeout_seconds);
  const char* addr_env = getenv("MASTER_ADDR");
  const bool addr_given = flags.master_addr.has_value() || (addr_env && *addr_env);
  if (flags.master_addr) o.master_addr = *flags.master_addr;
  else if (addr_env && *addr_env) o.master_addr = addr_env;

  const auto from = [](const Source& s) { return s.name.empty() ? std::string("the default") : s.name; };
  if (o.world_size < 1) throw Error("world size " + std::to_string(o.world_size) + " (from " + from(world) + ") is below 1");
  if (o.rank < 0 || o.rank >= o.world_size)
    throw Error("rank " + std::to_string(o.rank) + " (from " + from(rank) + ") is not in 0.." + std::to_string(o.world_size - 1) +
                " for world size " + std::to_string(o.world_size) + " (from " + from(world) + ")");
  if (o.local_rank < 0) throw Error("local rank " + std::to_string(o.local_rank) + " (from " + from(local) + ") is below 0");
  if (o.master_port < 1 || o.master_port > 65535)
    throw Error("master port " + std::to_string(o.master_port) + " (from " + from(port) + ") is not a TCP port");
  if (flags.timeout_seconds < 1) throw Error("--dist-timeout " + std::to_string(flags.timeout_seconds) + " is below 1 second");
  if (o.world_size > 1 && !addr_given && in_srun_step && env_int(getenv, "SLURM_NNODES").value_or(1) > 1)
    throw Error("a data-parallel Slurm step over several nodes needs the master address: set MASTER_ADDR to the first node "
                "(scontrol show hostnames \"$SLURM_JOB_NODELIST\" | head -n 1; scripts/slurm/train.sbatch does) or pass --master-addr");
  return o;
}

}  // namespace zsm
