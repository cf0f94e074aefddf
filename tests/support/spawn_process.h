#pragma once
// Starts a program without a shell and without waiting for it (the caller waits or kills), with
// this process's environment plus `extra_env` ("NAME=value", e.g. ZSM_TEST_KILL_AT=...).
#include <sys/types.h>

#include <string>
#include <vector>

namespace zsm::testing {

// `args[0]` is the program's path. Returns its pid; throws std::runtime_error when it cannot start.
pid_t spawn_process(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {});

}  // namespace zsm::testing
