#include "cli/omp_wait_policy.h"

#include <unistd.h>

#include <cstdlib>
#include <string_view>

namespace zsm::cli {
namespace {

// The subcommands whose work runs on libtorch.
bool runs_libtorch(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.empty() || arg[0] == '-') continue;  // global flags come before the subcommand
    return arg == "train";
  }
  return false;
}

}  // namespace

void reexec_with_passive_omp_wait_policy_if_needed(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || !runs_libtorch(argc, argv)) return;
  if (setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // execv only returns on failure: go on with libgomp's default policy.
}

}  // namespace zsm::cli
