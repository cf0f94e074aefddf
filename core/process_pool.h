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
// but not started are sent again, to the replacement). A worker that ends is blamed on the
// request it was answering only when a second worker ends on it too: the first may have died of
// something else (killed while idle, out of memory) before reading it.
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

  // Why a request has no reply.
  enum class Failure {
    kNone,
    kWorkerDied,    // its worker ended (crashed, exited, broke the protocol) while working on it
    kTimedOut,      // its worker gave no answer within reply_timeout and was stopped
    kNoWorker,      // no worker was left to send it to
  };
  struct Reply {
    bool ok = false;
    std::string payload;  // the worker's reply frame (ok)
    Failure failure = Failure::kNone;
    std::string error;    // what went wrong (not ok): "its worker process ended before answering (it was
                          // killed by signal 11 (Segmentation fault))"
  };
  // Called once per request on the dispatcher thread; must not throw and should not block long.
  using Callback = std::function<void(Reply)>;

  // Starts every worker; they load while the caller does other work. Throws Error naming the
  // program when one cannot be started.
  explicit ProcessPool(Options options);
  // Waits for the first worker's hello, then starts handing out requests (submit() before this only
  // queues); the others take requests as their hellos come in, and one that fails to start is
  // logged and left out. Throws Error naming the program and what went wrong (the first failure)
  // when none says hello in time; the pool is then of no use.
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

  // Workers replaced so far (after a crash, an exit, a timeout or a protocol error).
  std::size_t replacements() const;
  // Workers that have said hello and are running now.
  std::size_t ready_workers() const;

 private:
  struct Job {
    std::string request;
    Callback done;
    bool retried = false;  // a worker already ended while it had this request
  };
  struct Slot {
    ChildProcess child;    // not running: the slot is empty
    pid_t pid = -1;        // the worker's process id, kept for messages after it is reaped
    bool greeted = false;  // its hello has come: it takes requests
    std::chrono::steady_clock::time_point start_deadline;  // for the hello
    FrameReader reader;    // of child.fd(), which is non-blocking on our side
    std::deque<Job> sent;  // in the order the worker answers them; the front one is being worked on
    std::chrono::steady_clock::time_point deadline;  // of the front one
  };

  // Spawns a worker into `slot`, to say hello by start_deadline. Logs and leaves the slot empty
  // when it cannot be started.
  void spawn_into(Slot& slot);
  // Reads what a starting worker sent: kIncomplete while its hello is not complete; kFrame once
  // it has said the right one; otherwise `problem` says what it did instead.
  FrameRead read_hello(Slot& slot, std::string& problem);
  // How a worker was lost: it ended by itself (crashed, exited), or we stopped it (it broke the
  // protocol, stopped reading, timed out).
  enum class Loss { kEndedByItself, kStopped };
  // The worker in `slot` is gone or stopped (`what` happened, `ended` says how it ended): the
  // request it was working on fails with `failure`, those it had not started are queued again,
  // and a new worker is spawned into the slot.
  void lose_worker(Slot& slot, Failure failure, Loss how, const std::string& what, const std::string& ended);
  void dispatch_loop();
  void assign_queued();
  void serve_replies(Slot& slot);
  void finish(Job& job, Reply reply);
  void count_ready();

  Options options_;
  std::vector<Slot> slots_;  // touched by the dispatcher thread only (after construction)
  int wake_fd_ = -1;         // eventfd: submit() and the destructor wake the dispatcher

  mutable std::mutex mutex_;
  std::deque<Job> queue_;
  std::size_t unanswered_ = 0;  // submitted, callback not yet returned
  std::condition_variable answered_all_;
  bool stopping_ = false;
  std::size_t replacements_ = 0;
  std::size_t ready_ = 0;

  std::thread dispatcher_;
};

}  // namespace zsm
