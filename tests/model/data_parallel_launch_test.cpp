// Which rank a process is (model/data_parallel_launch.h): flags, then torchrun's variables, then
// Slurm's inside an srun step, then one process.
#include "model/data_parallel_launch.h"

#include <gtest/gtest.h>

#include <map>

#include "core/error.h"

namespace zsm {
namespace {

struct FakeEnvironment {
  std::map<std::string, std::string> vars;
  std::function<const char*(const char*)> getenv() const {
    return [this](const char* name) -> const char* {
      auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  }
};

void expect_options(const DataParallelOptions& o, int world_size, int rank, const std::string& master_addr, int master_port) {
  EXPECT_EQ(o.world_size, world_size);
  EXPECT_EQ(o.rank, rank);
  EXPECT_EQ(o.master_addr, master_addr);
  EXPECT_EQ(o.master_port, master_port);
}

TEST(DataParallelLaunch, NothingGivenIsOneProcessOnLoopback) {
  const FakeEnvironment env;
  expect_options(resolve_data_parallel_options({}, env.getenv()), 1, 0, "127.0.0.1", 29500);
}

TEST(DataParallelLaunch, FlagsWinOverTorchrunVariablesWhichWinOverSlurm) {
  FakeEnvironment env;
  env.vars = {{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"MASTER_ADDR", "node7"}, {"MASTER_PORT", "1234"}, {"LOCAL_RANK", "1"},
              {"SLURM_PROCID", "5"}, {"SLURM_NTASKS", "8"}, {"SLURM_LOCALID", "2"}};
  const auto from_env = resolve_data_parallel_options({}, env.getenv());
  expect_options(from_env, 4, 3, "node7", 1234);
  EXPECT_EQ(from_env.local_rank, 1);
  DataParallelFlags flags;
  flags.world_size = 2;
  flags.rank = 1;
  flags.master_addr = "10.0.0.1";
  flags.master_port = 4321;
  expect_options(resolve_data_parallel_options(flags, env.getenv()), 2, 1, "10.0.0.1", 4321);
}

TEST(DataParallelLaunch, SlurmCountsInsideAnSrunStepOnly) {
  FakeEnvironment env;
  env.vars = {{"SLURM_NTASKS", "8"}, {"SLURM_STEP_NUM_TASKS", "6"}, {"SLURM_LOCALID", "2"}, {"SLURM_NNODES", "1"}};
  EXPECT_EQ(resolve_data_parallel_options({}, env.getenv()).world_size, 1);  // a batch script's own shell
  env.vars.emplace("SLURM_PROCID", "5");
  const auto o = resolve_data_parallel_options({}, env.getenv());
  EXPECT_EQ(o.world_size, 6);  // the step's tasks, not the job's
  EXPECT_EQ(o.rank, 5);
  EXPECT_EQ(o.local_rank, 2);
}

TEST(DataParallelLaunch, ErrorsNameTheSetting) {
  FakeEnvironment env;
  env.vars = {{"WORLD_SIZE", "two"}};
  try {
    resolve_data_parallel_options({}, env.getenv());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("WORLD_SIZE=two is not an integer"), std::string::npos) << e.what();
  }
  env.vars = {{"WORLD_SIZE", "2"}, {"RANK", "2"}};
  try {
    resolve_data_parallel_options({}, env.getenv());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 2 (from RANK) is not in 0..1"), std::string::npos) << e.what();
  }
  env.vars = {{"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "4"}, {"SLURM_NNODES", "2"}};
  try {
    resolve_data_parallel_options({}, env.getenv());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs the master address"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
