#pragma once
// A fixed number of worker processes running one program, each answering every request frame with
// one reply frame (core/message_frames) over its socket (core/child_process). submit() queues a
// request and returns at once; one dispatcher thread hands queued requests to idle workers, waits
// on their sockets with poll() and calls each request's callback with its reply.
//
// Why processes: a library with one global lock (HDF5's thread-safe build) runs one call at a time
// per process however many threads call it; N processes have N locks. A worker that crashes on a
// damaged input, or hangs, takes only its own request down: that request gets an error reply that
// says what happened, the worker is replaced, and the other requests go on (those it had been sent
// but not started are sent again, to the replacement).
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/child_process.h"
#include "core/message_frames.h"

namespace zsm {

class ProcessPool {
 public:
  struct Options {
    std::string program;             // path of the worker program
    std::vector<std::string> args;   // its arguments
    std::size_t workers = 1;
    std::string hello;               // the first frame a started worker must send
    std::chrono::milliseconds start_timeout{30'000};
    std::chrono::milliseconds reply_timeout{600'000};  // per request, from when its worker starts on it
    // Requests sent to a worker before its earlier ones are answered (it answers in order), so it
    // starts on the next one as soon as it replies, without waiting for us; it is topped up, in
    // one write, once half of them are answered.
    std::size_t requests_per_worker = 4;
  };

  struct Reply {
    bool ok = false;
    std::string payload;  // the worker's reply frame (ok)
    std::string error;    // what went wrong (not ok): "its worker process ended before answering (it was
                          // killed by signal 11 (Segmentation fault))"
  };
  // Called once per request on the dispatcher thread; must not throw and should not block long.
  using Callback = std::function<void(Reply)>;

  // Starts every worker; they load while the caller does other work. Throws Error naming the
  // program when one cannot be started.
  explicit ProcessPool(Options options);
  // Waits for the first worker's hello, then starts handing out requests (submit() before this only
  // queues); the others take requests as their hellos come in. Throws Error naming the program and
  // what went wrong when the first to answer does not say hello (not our worker program, or it
  // died) or none answers in time; the pool is then of no use. A later one that fails to start is
  // logged and left out.
  void wait_until_ready();
  // Finishes every request already submitted (their callbacks run), then stops the workers.
  ~ProcessPool();
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  // Thread-safe; never blocks on the workers (the queue is unbounded: bound it upstream).
  void submit(std::string request, Callback done);
  // Blocks until every request submitted so far has been answered and its callback has returned.
  // Callers whose callbacks point into objects that are about to go away call this first.
  void drain();

  std::size_t workers() const { return slots_.size(); }
  // Workers replaced so far after a crash or a timeout.
  std::size_t replacements() const;

 private:
  struct Job {
    std::string request;
    Callback done;
  };
  struct Slot {
    ChildProcess child;
    bool greeted = false;  // its hello has come: it takes requests
    std::chrono::steady_clock::time_point start_deadline;  // for the hello
    FrameReader reader;    // of child.fd()
    std::deque<Job> sent;  // in the order the worker answers them; the front one is being worked on
    std::chrono::steady_clock::time_point deadline;  // of the front one
  };

  // Starts a worker into `slot` and waits for its hello. Throws Error when it does not say it.
  void start_worker(Slot& slot) const;
  void expect_hello(Slot& slot) const;
  // Reads the hello of a started worker whose socket is readable; false (logged, the worker
  // stopped) when it is not one.
  bool take_hello(Slot& slot);
  // A new worker in the slot of one that has been stopped (logged, the slot left empty, when it fails).
  void replace_worker(Slot& slot);
  void dispatch_loop();
  void assign_queued();
  void fail_and_replace(Slot& slot, const std::string& what, bool kill);
  void finish(Job& job, Reply reply);

  Options options_;
  std::vector<Slot> slots_;  // touched by the dispatcher thread only (after construction)
  int wake_fd_ = -1;         // eventfd: submit() and the destructor wake the dispatcher

  mutable std::mutex mutex_;
  std::deque<Job> queue_;
  std::size_t unanswered_ = 0;  // submitted, callback not yet returned
  std::condition_variable answered_all_;
  bool stopping_ = false;
  std::size_t replacements_ = 0;

  std::thread dispatcher_;
};

}  // namespace zsm
