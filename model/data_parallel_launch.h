#pragma once
// Which process of a data-parallel run this is, from the command line and the launcher's
// environment. For each setting the first that is given wins:
//   1. the flag (--world-size, --rank, --local-rank, --master-addr, --master-port);
//   2. the variables torchrun and most launchers set: WORLD_SIZE, RANK, LOCAL_RANK, MASTER_ADDR,
//      MASTER_PORT;
//   3. inside an `srun` step (SLURM_PROCID set): SLURM_STEP_NUM_TASKS (else SLURM_NTASKS),
//      SLURM_PROCID, SLURM_LOCALID;
//   4. world size 1, rank 0, local rank 0, 127.0.0.1, port 29500.
// A multi-node Slurm step (SLURM_NNODES > 1) with a world size above 1 must be given the master
// address (scripts/slurm/train.sbatch sets MASTER_ADDR): there is no loopback default across nodes.
#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "model/data_parallel_group.h"

namespace zsm {

struct DataParallelFlags {
  std::optional<int> world_size, rank, local_rank, master_port;
  std::optional<std::string> master_addr;
  int timeout_seconds = 300;
};

// `getenv` returns nullptr for an unset variable (std::getenv by default). Error naming the flag or
// variable when a value is not a number or the rank is outside the world.
DataParallelOptions resolve_data_parallel_options(
    const DataParallelFlags& flags, const std::function<const char*(const char*)>& getenv = [](const char* name) { return std::getenv(name); });

}  // namespace zsm
