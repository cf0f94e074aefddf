#pragma once
// A program started as a child process and spoken to over one socket: the child's standard input
// and output are both the far end of a Unix socket pair (standard error is inherited, so its log
// lines reach ours). Closing our end is the child's signal to finish: it reads end of stream.
// Move-only; the destructor closes the socket, gives the child a moment to exit, then kills it
// and reaps it (a child stuck in the kernel even after SIGKILL is left to end by itself).
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace zsm {

class ChildProcess {
 public:
  // Starts `program` with `args` (argv[1..]). Throws Error naming the program when it cannot be
  // started (missing, not executable, no resources). The child inherits our environment.
  static ChildProcess spawn(const std::string& program, const std::vector<std::string>& args);

  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  int fd() const { return fd_; }  // our end of the socket; -1 once stopped

  // Kills the child (SIGKILL) and reaps it, waiting at most `grace` (a process stuck in the kernel
  // dies only when its system call returns). What ended it, as `describe_exit` says.
  std::string kill_and_reap(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  // Closes our end, waits up to `grace` for the child to exit by itself, else kills it; reaps.
  std::string stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  // Closes our end only: the child reads end of stream and starts to exit (stop() then reaps it).
  // Stopping several children this way first lets them exit at the same time.
  void close_socket();

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
};

// "exited with status 3", "was killed by signal 11 (Segmentation fault)": from a waitpid status.
std::string describe_exit(int wait_status);

}  // namespace zsm
