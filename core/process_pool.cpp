#include "core/process_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/log.h"
#include "core/message_frames.h"

namespace zsm {
namespace {

using Clock = std::chrono::steady_clock;

std::string seconds_text(std::chrono::milliseconds ms) {
  const auto s = static_cast<double>(ms.count()) / 1000.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0)
    throw Error(std::string("cannot make the worker socket non-blocking (") + std::strerror(errno) + ")");
}

}  // namespace

ProcessPool::ProcessPool(Options options) : options_(std::move(options)) {
  if (options_.workers == 0) throw Error("a process pool needs at least one worker");
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) throw Error(std::string("cannot create the worker pool's event descriptor (") + std::strerror(errno) + ")");
  slots_.resize(options_.workers);
  try {
    for (auto& slot : slots_) {  // all start at once; each must then say hello (wait_until_ready)
      slot.child = ChildProcess::spawn(options_.program, options_.args);
      slot.pid = slot.child.pid();
      slot.reader = FrameReader(slot.child.fd());
      set_nonblocking(slot.child.fd());
      slot.start_deadline = Clock::now() + options_.start_timeout;
    }
  } catch (...) {
    slots_.clear();  // stops the ones started
    ::close(wake_fd_);
    throw;
  }
}

void ProcessPool::wait_until_ready() {
  if (dispatcher_.joinable()) return;
  // Requests start with the first worker ready; one that fails to start is left out, and only
  // when every one has failed (not our program, or it cannot load) is the pool of no use.
  std::string first_problem;
  bool any_ready = false;
  while (!any_ready) {
    std::vector<pollfd> fds;
    std::vector<Slot*> starting;
    for (auto& slot : slots_)
      if (slot.child.running() && !slot.greeted) {
        fds.push_back(pollfd{slot.child.fd(), POLLIN, 0});
        starting.push_back(&slot);
      }
    if (starting.empty()) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(starting.front()->start_deadline - Clock::now());
    const int r = ::poll(fds.data(), fds.size(), static_cast<int>(std::max<std::int64_t>(0, left.count())));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      for (Slot* slot : starting) slot->child.kill_and_reap();
      if (first_problem.empty()) first_problem = "no worker process said hello within " + seconds_text(options_.start_timeout);
      break;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      std::string problem;
      const FrameRead got = read_hello(*starting[i], problem);
      if (got == FrameRead::kFrame) any_ready = true;
      else if (got != FrameRead::kIncomplete && first_problem.empty()) first_problem = problem;
    }
  }
  if (!any_ready) {
    slots_.clear();
    throw Error(options_.program + ": " + first_problem);
  }
  count_ready();
  dispatcher_ = std::thread([this] { dispatch_loop(); });
}

ProcessPool::~ProcessPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  if (dispatcher_.joinable()) dispatcher_.join();
  else drain();
  // Every worker reads end of stream and exits, all at once; then each is reaped. One still
  // loading has nothing to finish and is killed.
  for (auto& slot : slots_) {
    if (slot.greeted) slot.child.close_socket();
    else if (slot.child.running()) slot.child.kill_and_reap();
  }
  slots_.clear();
  ::close(wake_fd_);
}

void ProcessPool::submit(std::string request, Callback done) {
  bool was_empty;
  {
    std::lock_guard lock(mutex_);
    ++unanswered_;
    was_empty = queue_.empty();
    queue_.push_back({std::move(request), std::move(done)});
  }
  // A queue that was not empty is the dispatcher's already: it takes from it whenever a worker has
  // room (it is woken by that worker's reply or hello), so only the first request needs a call.
  if (was_empty) {
    const std::uint64_t one = 1;
    (void)!::write(wake_fd_, &one, sizeof one);
  }
}

std::size_t ProcessPool::replacements() const {
  std::lock_guard lock(mutex_);
  return replacements_;
}

std::size_t ProcessPool::ready_workers() const {
  std::lock_guard lock(mutex_);
  return ready_;
}

void ProcessPool::count_ready() {
  const auto n = static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.greeted && s.child.running(); }));
  std::lock_guard lock(mutex_);
  ready_ = n;
}

void ProcessPool::spawn_into(Slot& slot) {
  slot.greeted = false;
  slot.sent.clear();
  try {
    slot.child = ChildProcess::spawn(options_.program, options_.args);
    slot.pid = slot.child.pid();
    slot.reader = FrameReader(slot.child.fd());
    set_nonblocking(slot.child.fd());
    slot.start_deadline = Clock::now() + options_.start_timeout;
  } catch (const Error& e) {
    log_error(std::string("worker pool: ") + e.what() + "; going on with one worker fewer");
  }
}

FrameRead ProcessPool::read_hello(Slot& slot, std::string& problem) {
  std::string hello, why;
  const FrameRead got = slot.reader.next(hello, &why);
  if (got == FrameRead::kIncomplete) return got;
  if (got == FrameRead::kFrame && hello == options_.hello) {
    slot.greeted = true;
    return got;
  }
  if (got == FrameRead::kFrame) {
    std::string shown = hello.substr(0, 60);
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    problem = "is not a zsm worker of this version: it greeted with \"" + shown + "\" instead of \"" + options_.hello +
              "\" (it " + slot.child.kill_and_reap() + ")";
  } else if (got == FrameRead::kEndOfStream) {
    problem = "a worker process ended before saying hello (it " + slot.child.stop(std::chrono::milliseconds(1000)) + ")";
  } else {
    problem = "a worker process sent no proper hello (" + why + "; it " + slot.child.kill_and_reap() + ")";
  }
  return got == FrameRead::kFrame ? FrameRead::kBroken : got;
}

void ProcessPool::finish(Job& job, Reply reply) {
  Callback done = std::move(job.done);
  job = {};
  try {
    done(std::move(reply));
  } catch (const std::exception& e) {
    log_error(std::string("worker pool: a reply callback failed: ") + e.what());
  }
  std::lock_guard lock(mutex_);
  if (--unanswered_ == 0) answered_all_.notify_all();
}

void ProcessPool::drain() {
  if (!dispatcher_.joinable()) {  // never ready: nothing will answer what is queued
    std::deque<Job> orphans;
    {
      std::lock_guard lock(mutex_);
      orphans.swap(queue_);
    }
    for (auto& job : orphans) finish(job, {false, "", Failure::kNoWorker, "the worker processes never started"});
    return;
  }
  std::unique_lock lock(mutex_);
  answered_all_.wait(lock, [&] { return unanswered_ == 0; });
}

void ProcessPool::lose_worker(Slot& slot, Failure failure, Loss how, const std::string& what, const std::string& ended) {
  const pid_t pid = slot.pid;  // the child may be reaped already (`ended` is evaluated first)
  std::deque<Job> sent;
  sent.swap(slot.sent);
  // The front request is blamed for an end only the second time (see the header).
  const bool retry = !sent.empty() && failure == Failure::kWorkerDied && !sent.front().retried;
  if (retry) sent.front().retried = true;
  {
    std::lock_guard lock(mutex_);
    ++replacements_;
    // Not started (or to be tried again): sent again, in order, ahead of the rest.
    for (std::size_t i = sent.size(); i-- > (retry ? 0u : 1u);) queue_.push_front(std::move(sent[i]));
  }
  if (retry) {
    log_debug("worker pool: worker process " + std::to_string(pid) + " " + what + " (it " + ended +
              "); replacing it and trying its request once more");
    sent.clear();
  } else if (sent.empty()) {  // nothing to blame it on
    log_warn("worker pool: worker process " + std::to_string(pid) + " " +
             (how == Loss::kEndedByItself ? std::string("ended while idle") : what) + " (it " + ended +
             "); replacing it");
  } else {
    log_debug("worker pool: worker process " + std::to_string(pid) + " " + what + " (it " + ended + "); replacing it");
    const std::string again = sent.front().retried ? ", as the one before it did" : "";
    finish(sent.front(), {false, "", failure, "its worker process " + what + again + " (it " + ended + ")"});
  }
  spawn_into(slot);
  count_ready();
}

void ProcessPool::assign_queued() {
  // A worker is topped up to requests_per_worker once it is down to half of that, with every new
  // request in one write: fewer system calls on both ends than one request per reply.
  const std::size_t low = options_.requests_per_worker / 2;
  std::string frames;
  for (auto& slot : slots_) {
    if (!slot.child.running() || !slot.greeted || slot.sent.size() > low) continue;
    const std::size_t first_new = slot.sent.size();
    {
      std::lock_guard lock(mutex_);
      while (slot.sent.size() < options_.requests_per_worker && !queue_.empty()) {
        slot.sent.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    if (slot.sent.size() == first_new) return;  // the queue is empty
    if (first_new == 0) slot.deadline = Clock::now() + options_.reply_timeout;
    frames.clear();
    for (std::size_t i = first_new; i < slot.sent.size(); ++i) append_frame(frames, slot.sent[i].request);
    if (!write_bytes(slot.child.fd(), frames)) {
      // The worker is gone (or stopped reading): what it said before it went is still in the
      // socket, and reading that tells how it ended (serve_replies). The new requests were never
      // sent: they go back to the queue.
      const std::string why = std::strerror(errno);
      {
        std::lock_guard lock(mutex_);
        while (slot.sent.size() > first_new) {
          queue_.push_front(std::move(slot.sent.back()));
          slot.sent.pop_back();
        }
      }
      serve_replies(slot);
      if (slot.child.running() && slot.greeted)  // it did not end: it does not take requests
        lose_worker(slot, Failure::kWorkerDied, Loss::kStopped, "stopped taking requests (" + why + ")", slot.child.kill_and_reap());
    }
  }
}

// Every reply that has arrived from a ready worker; how it ended when its socket says so.
void ProcessPool::serve_replies(Slot& slot) {
  for (;;) {
    std::string reply, problem;
    const FrameRead got = slot.reader.next(reply, &problem);
    if (got == FrameRead::kIncomplete) return;
    if (got == FrameRead::kEndOfStream) {
      lose_worker(slot, Failure::kWorkerDied, Loss::kEndedByItself, "ended before answering", slot.child.stop(std::chrono::milliseconds(1000)));
      return;
    }
    if (got == FrameRead::kBroken) {
      lose_worker(slot, Failure::kWorkerDied, Loss::kStopped, "broke off its answer: " + problem, slot.child.kill_and_reap());
      return;
    }
    if (slot.sent.empty()) {  // an answer to nothing: not a worker we can trust
      log_error("worker pool: worker process " + std::to_string(slot.child.pid()) +
                " answered a request it was not sent; replacing it");
      lose_worker(slot, Failure::kWorkerDied, Loss::kStopped, "answered a request it was not sent", slot.child.kill_and_reap());
      return;
    }
    Job done = std::move(slot.sent.front());
    slot.sent.pop_front();
    slot.deadline = Clock::now() + options_.reply_timeout;  // the next one starts now
    finish(done, {true, std::move(reply), Failure::kNone, ""});
  }
}

void ProcessPool::dispatch_loop() {
  std::vector<pollfd> fds;
  std::vector<Slot*> polled;
  for (;;) {
    assign_queued();
    const bool any_alive = std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.child.running(); });
    if (!any_alive) {  // nothing can answer: every queued request fails
      std::deque<Job> orphans;
      {
        std::lock_guard lock(mutex_);
        orphans.swap(queue_);
      }
      for (auto& job : orphans)
        finish(job, {false, "", Failure::kNoWorker, "no worker process is left to read it (see the errors above)"});
    }
    const bool any_busy = std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return !s.sent.empty(); });
    {
      std::lock_guard lock(mutex_);
      if (stopping_ && queue_.empty() && !any_busy) return;
    }

    // Every running worker is watched: a busy one for its replies, a starting one for its hello,
    // an idle one for dying (or for saying what it was not asked).
    fds.assign(1, pollfd{wake_fd_, POLLIN, 0});
    polled.clear();
    auto next_deadline = Clock::time_point::max();
    for (auto& slot : slots_) {
      if (!slot.child.running()) continue;
      fds.push_back(pollfd{slot.child.fd(), POLLIN, 0});
      polled.push_back(&slot);
      if (!slot.greeted) next_deadline = std::min(next_deadline, slot.start_deadline);
      else if (!slot.sent.empty()) next_deadline = std::min(next_deadline, slot.deadline);
    }
    int timeout_ms = -1;
    // Requests queued again after a lost worker may wait for a ready one with room: no sleeping.
    const std::size_t low = options_.requests_per_worker / 2;
    const bool room = std::any_of(slots_.begin(), slots_.end(), [&](const Slot& s) {
      return s.child.running() && s.greeted && s.sent.size() <= low;
    });
    bool queued;
    {
      std::lock_guard lock(mutex_);
      queued = !queue_.empty();
    }
    if (room && queued) next_deadline = Clock::now();
    if (next_deadline != Clock::time_point::max()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next_deadline - Clock::now()).count();
      timeout_ms = static_cast<int>(std::clamp<std::int64_t>(left + 1, 0, 60'000));
    }
    const int r = ::poll(fds.data(), fds.size(), timeout_ms);
    if (r < 0 && errno != EINTR) {
      log_error(std::string("worker pool: poll failed (") + std::strerror(errno) + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    if (fds[0].revents & POLLIN) {
      std::uint64_t count;
      (void)!::read(wake_fd_, &count, sizeof count);
    }
    const auto now = Clock::now();
    for (std::size_t i = 0; i < polled.size(); ++i) {
      Slot& slot = *polled[i];
      if (!slot.child.running()) continue;
      if (!slot.greeted) {  // still starting
        std::string problem;
        const FrameRead got = fds[i + 1].revents != 0 ? read_hello(slot, problem) : FrameRead::kIncomplete;
        if (got == FrameRead::kFrame) {
          count_ready();
        } else if (got != FrameRead::kIncomplete) {
          log_error("worker pool: " + options_.program + ": " + problem + "; going on with one worker fewer");
        } else if (now >= slot.start_deadline) {
          log_error("worker pool: " + options_.program + ": a worker process did not start within " +
                    seconds_text(options_.start_timeout) + " (it " + slot.child.kill_and_reap() +
                    "); going on with one worker fewer");
        }
        continue;
      }
      if (fds[i + 1].revents != 0) serve_replies(slot);
      if (slot.child.running() && slot.greeted && !slot.sent.empty() && Clock::now() >= slot.deadline)
        lose_worker(slot, Failure::kTimedOut, Loss::kStopped, "gave no answer within " + seconds_text(options_.reply_timeout) + " and was stopped",
                    slot.child.kill_and_reap());
    }
  }
}

}  // namespace zsm
