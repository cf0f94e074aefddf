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

TEST(DataParallelLaunch, NothingGivenIsOneProcessOnLoopback) {
  const FakeEnvironment env;
  const auto o = resolve_data_parallel_options({}, env.getenv());
  EXPECT_EQ(o.world_size, 1);
  EXPECT_EQ(o.rank, 0);
  EXPECT_EQ(o.master_addr, "127.0.0.1");
  EXPECT_EQ(o.master_port, 29500);
}

TEST(DataParallelLaunch, FlagsWinOverTorchrunVariablesWhichWinOverSlurm) {
  FakeEnvironment env;
  env.vars = {{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"MASTER_ADDR", "node7"}, {"MASTER_PORT", "1234"}, {"LOCAL_RANK", "1"},
              {"SLURM_PROCID", "5"}, {"SLURM_NTASKS", "8"}, {"SLURM_LOCALID", "2"}};
  auto o = resolve_data_parallel_options({}, env.getenv());
  EXPECT_EQ(o.world_size, 4);
  EXPECT_EQ(o.rank, 3);
  EXPECT_EQ(o.local_rank, 1);
  EXPECT_EQ(o.master_addr, "node7");
  EXPECT_EQ(o.master_port, 1234);
  DataParallelFlags flags;
  flags.world_size = 2;
  flags.rank = 1;
  flags.master_addr = "10.0.0.1";
  flags.master_port = 4321;
  o = resolve_data_parallel_options(flags, env.getenv());
  EXPECT_EQ(o.world_size, 2);
  EXPECT_EQ(o.rank, 1);
  EXPECT_EQ(o.master_addr, "10.0.0.1");
  EXPECT_EQ(o.master_port, 4321);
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
