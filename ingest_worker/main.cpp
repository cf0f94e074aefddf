// zsm-ingest-worker: the process `zsm-pipeline ingest` starts, one per job, to read and validate
// PATS interval files. Not for direct use: it speaks a binary protocol on its standard input and
// output, which are a socket to the ingest that started it. Each worker has its own HDF5 library
// instance and so its own HDF5 lock (why ingest reads in processes: pipeline/ingest_graph.h).
//
// Everything about the worker is in this folder:
//   protocol.h  the messages (a hello, then one request per interval file, one reply per request)
//   service.h   what the worker does with them: nodes/interval_read_node on each request
//   program.h   how ingest finds this program: $ZSM_INGEST_WORKER, else beside the running
//               program (an installed copy), else the one the build tree made
//   main.cpp    this program
//   interval_worker_read_node.h  ingest's end: the flow-graph node that sends the requests
//               through core/process_pool and turns the replies into outcomes
// The program links the ingest nodes only, no libtorch or OpenCV, so
// it starts in milliseconds (a ctest checks what it loads).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ingest_worker/service.h"

int main(int argc, char** argv) {
  if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf(
        "zsm-ingest-worker: reads and validates PATS interval files for `zsm-pipeline ingest`, which\n"
        "starts one per job and talks to it over standard input and output. Not meant to be run by hand.\n");
    return 0;
  }
  if (::isatty(STDIN_FILENO)) {
    std::fprintf(stderr, "zsm-ingest-worker: started by `zsm-pipeline ingest`, not by hand (see --help)\n");
    return 2;
  }
  const int status = zsm::serve_interval_reads(STDIN_FILENO, STDOUT_FILENO);
  // Straight out: nothing is buffered (replies go out as whole frames, logs unbuffered on stderr)
  // and the HDF5 files were read-only images, so the library's clean-up at exit (and every static
  // destructor) would only delay ingest, which waits for its workers to end.
  std::_Exit(status);
}
