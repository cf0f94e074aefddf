#pragma once
// The worker side of read/validate in separate processes: answers IntervalReadRequest frames on
// `in_fd` with IntervalOutcome frames on `out_fd`, one by one, running IntervalReadNode on each.
// Sends kIntervalReadHello first; returns 0 when the input ends cleanly (ingest is done), 1 when
// the stream breaks or a request does not decode (a message says why on stderr).
namespace zsm {

int serve_interval_reads(int in_fd, int out_fd);

}  // namespace zsm
