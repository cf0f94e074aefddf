// An ingest worker for the ingest-graph tests: the real service (ingest_worker/service, so the real
// protocol and IntervalReadNode), but it crashes (SIGSEGV) on a file whose path contains "crash-me"
// and hangs on one whose path contains "hang-me", as the HDF5 library might on a damaged file.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <string>

#include "ingest_worker/service.h"

int main() {
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  return zsm::serve_interval_reads(STDIN_FILENO, STDOUT_FILENO, [](const zsm::IntervalReadRequest& request) {
    if (request.item.path.find("crash-me") != std::string::npos) raise(SIGSEGV);
    if (request.item.path.find("hang-me") != std::string::npos) pause();
  });
}
