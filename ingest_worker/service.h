#pragma once
// The ingest worker's service, what zsm-ingest-worker runs (ingest_worker/main.cpp): answers
// IntervalReadRequest frames on `in_fd` with IntervalOutcome frames on `out_fd` (ingest_worker/
// protocol.h), one by one, running nodes/interval_read_node on each. Sends kIntervalReadHello first;
// returns 0 when the input ends cleanly (ingest is done), 1 when the stream breaks or a request
// does not decode (a message says why on stderr).
#include <functional>

#include "ingest_worker/protocol.h"

namespace zsm {

// `before_each`, when set, sees each decoded request before it is read: the test doubles under
// tests/programs crash or hang there, as the HDF5 library might on a damaged file.
int serve_interval_reads(int in_fd, int out_fd,
                         const std::function<void(const IntervalReadRequest&)>& before_each = {});

}  // namespace zsm
