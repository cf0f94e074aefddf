#pragma once
// libtorch's OpenMP threads (libgomp) spin while they wait for work by default. On a machine
// whose cores are also busy with anything else (CI, a build, a second job), spinning threads steal
// the cores from the ones doing the work: a `train` epoch was measured 5x slower with 2 threads
// than with 1 on a loaded 2-core machine, and as fast as 1 thread with OMP_WAIT_POLICY=PASSIVE.
// libgomp reads the variable only when it loads, before main(), so the program sets it and
// re-executes itself once, for the subcommands that run libtorch. A user's own setting wins.
namespace zsm::cli {

// Returns only when no re-execution was needed (or it failed; then it carries on as it is).
void reexec_with_passive_omp_wait_policy_if_needed(int argc, char** argv);

}  // namespace zsm::cli
