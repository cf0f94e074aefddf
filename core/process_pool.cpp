#include "core/process_pool.h"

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

// Waits until `fd` is readable or `timeout` passes. False on timeout.
bool wait_readable(int fd, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(0, left.count())));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return true;  // let the read report the problem
  }
}

}  // namespace

ProcessPool::ProcessPool(Options options) : options_(std::move(options)) {
  if (options_.workers == 0) throw Error("a process pool needs at least one worker");
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) throw Error(std::string("cannot create the worker pool's event descriptor (") + std::strerror(errno) + ")");
  try {
    slots_.resize(options_.workers);
    for (auto& slot : slots_) {  // all start at once; each must then say hello (wait_until_ready)
      slot.child = ChildProcess::spawn(options_.program, options_.args);
      slot.reader = FrameReader(slot.child.fd());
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
  try {
    // The first to answer must be a worker of ours; workers load at the same time, each as fast as
    // the machine lets it, so requests start with the first one ready.
    std::vector<pollfd> fds;
    for (auto& slot : slots_) fds.push_back(pollfd{slot.child.fd(), POLLIN, 0});
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(slots_.front().start_deadline - Clock::now());
    int r;
    do r = ::poll(fds.data(), fds.size(), static_cast<int>(std::max<std::int64_t>(0, left.count())));
    while (r < 0 && errno == EINTR);
    if (r <= 0)
      throw Error(options_.program + ": no worker process started within " + seconds_text(options_.start_timeout));
    for (std::size_t i = 0; i < fds.size(); ++i)
      if (fds[i].revents != 0) {
        expect_hello(slots_[i]);
        slots_[i].greeted = true;
        break;
      }
  } catch (...) {
    slots_.clear();
    throw;
  }
  dispatcher_ = std::thread([this] { dispatch_loop(); });
}

bool ProcessPool::take_hello(Slot& slot) {
  try {
    expect_hello(slot);
    slot.greeted = true;
    return true;
  } catch (const Error& e) {
    log_error(std::string("worker pool: ") + e.what() + "; going on with one worker fewer");
    return false;
  }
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
  // room (it is woken by that worker's reply), so only the first request needs a wake-up call.
  if (was_empty) {
    const std::uint64_t one = 1;
    (void)!::write(wake_fd_, &one, sizeof one);
  }
}

std::size_t ProcessPool::replacements() const {
  std::lock_guard lock(mutex_);
  return replacements_;
}

void ProcessPool::expect_hello(Slot& slot) const {
  std::string hello, problem;
  if (!wait_readable(slot.child.fd(), options_.start_timeout))
    throw Error(options_.program + ": the worker process did not start within " + seconds_text(options_.start_timeout) +
                " (it " + slot.child.kill_and_reap() + ")");
  if (slot.reader.next(hello, &problem) != FrameRead::kFrame || hello != options_.hello) {
    const std::string ended = slot.child.stop(std::chrono::milliseconds(1000));
    throw Error(options_.program + ": is not a worker for this version of zsm-pipeline (it " + ended +
                " without the expected greeting" + (problem.empty() ? "" : ": " + problem) + ")");
  }
}

void ProcessPool::start_worker(Slot& slot) const {
  slot.greeted = false;
  slot.child = ChildProcess::spawn(options_.program, options_.args);
  slot.reader = FrameReader(slot.child.fd());
  expect_hello(slot);
  slot.greeted = true;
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
    for (auto& job : orphans) finish(job, {false, "", "the worker processes never started"});
    return;
  }
  std::unique_lock lock(mutex_);
  answered_all_.wait(lock, [&] { return unanswered_ == 0; });
}

void ProcessPool::fail_and_replace(Slot& slot, const std::string& what, bool kill) {
  const pid_t pid = slot.child.pid();
  const std::string ended = kill ? slot.child.kill_and_reap() : slot.child.stop(std::chrono::milliseconds(1000));
  Job culprit = std::move(slot.sent.front());  // a worker answers in order: it died on the front one
  slot.sent.pop_front();
  {
    std::lock_guard lock(mutex_);
    for (auto it = slot.sent.rbegin(); it != slot.sent.rend(); ++it) queue_.push_front(std::move(*it));  // not started: again
  }
  slot.sent.clear();
  log_debug("worker pool: worker process " + std::to_string(pid) + " " + what + " (it " + ended + "); replacing it");
  finish(culprit, {false, "", "its worker process " + what + " (it " + ended + ")"});
  replace_worker(slot);
}

void ProcessPool::replace_worker(Slot& slot) {
  {
    std::lock_guard lock(mutex_);
    ++replacements_;
  }
  try {
    start_worker(slot);
  } catch (const Error& e) {
    log_error(std::string("worker pool: ") + e.what() + "; going on with one worker fewer");
  }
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
    if (!write_bytes(slot.child.fd(), frames))
      fail_and_replace(slot, std::string("could not be sent a request (") + std::strerror(errno) + ")", true);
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
      for (auto& job : orphans) finish(job, {false, "", "no worker process is left to do it (see the errors above)"});
    }
    const bool any_busy = std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return !s.sent.empty(); });
    {
      std::lock_guard lock(mutex_);
      if (stopping_ && queue_.empty() && !any_busy) return;
    }

    fds.assign(1, pollfd{wake_fd_, POLLIN, 0});
    polled.clear();
    auto next_deadline = Clock::time_point::max();
    for (auto& slot : slots_) {
      const bool starting = slot.child.running() && !slot.greeted;
      if (slot.sent.empty() && !starting) continue;
      fds.push_back(pollfd{slot.child.fd(), POLLIN, 0});
      polled.push_back(&slot);
      next_deadline = std::min(next_deadline, starting ? slot.start_deadline : slot.deadline);
    }
    int timeout_ms = -1;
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
      if (!slot.greeted) {  // still starting
        if (fds[i + 1].revents != 0) take_hello(slot);
        else if (now >= slot.start_deadline) {
          log_error("worker pool: " + options_.program + ": a worker process did not start within " +
                    seconds_text(options_.start_timeout) + " (it " + slot.child.kill_and_reap() +
                    "); going on with one worker fewer");
        }
        continue;
      }
      if (fds[i + 1].revents != 0) {
        // One read may have brought several replies: serve every buffered one.
        do {
          std::string reply, problem;
          const FrameRead got = slot.reader.next(reply, &problem);
          if (got != FrameRead::kFrame) {
            fail_and_replace(slot, got == FrameRead::kEndOfStream ? "ended before answering" : "broke off its answer: " + problem,
                             got != FrameRead::kEndOfStream);
            break;
          }
          if (slot.sent.empty()) {  // an answer to nothing: not a worker we can trust
            log_error("worker pool: worker process " + std::to_string(slot.child.pid()) +
                      " answered a request it was not sent; replacing it");
            slot.child.kill_and_reap();
            replace_worker(slot);
            break;
          }
          Job done = std::move(slot.sent.front());
          slot.sent.pop_front();
          slot.deadline = Clock::now() + options_.reply_timeout;  // the next one starts now
          finish(done, {true, std::move(reply), ""});
        } while (slot.reader.has_frame());
      } else if (now >= slot.deadline) {
        fail_and_replace(slot, "gave no answer within " + seconds_text(options_.reply_timeout) + " and was stopped", true);
      }
    }
  }
}

}  // namespace zsm
