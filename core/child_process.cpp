#include "core/child_process.h"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <thread>
#include <utility>

#include "core/error.h"

extern char** environ;

namespace zsm {
namespace {

// waitpid for `pid`, giving up after `grace`; 0 when it has not ended by then. Sleeps on a pidfd
// (woken the moment the child ends) where the kernel has them (Linux 5.3), else polls.
pid_t wait_for(pid_t pid, int& status, std::chrono::milliseconds grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  // Through syscall(): bookworm's <sys/pidfd.h> declares pidfd_open without C linkage.
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  auto pause = std::chrono::microseconds(100);
  pid_t r;
  for (;;) {
    r = ::waitpid(pid, &status, WNOHANG);
    if (r != 0 || std::chrono::steady_clock::now() >= deadline) break;
    if (pidfd >= 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      pollfd p{pidfd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(1, left.count())));
    } else {
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::microseconds(5000));
    }
  }
  if (pidfd >= 0) ::close(pidfd);
  return r;
}

}  // namespace

std::string describe_exit(int wait_status) {
  if (WIFEXITED(wait_status)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    const char* name = ::strsignal(sig);
    return "was killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  return "ended (wait status " + std::to_string(wait_status) + ")";
}

ChildProcess ChildProcess::spawn(const std::string& program, const std::vector<std::string>& args) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw Error(program + ": cannot create a socket to the worker (" + std::strerror(errno) + ")");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The socket becomes its standard input and output (dup2 clears close-on-exec on the copies);
  // every other descriptor of ours above standard error is closed in the child, close-on-exec or
  // not (a database, another worker's socket), so that it holds nothing of ours open.
  posix_spawn_file_actions_adddup2(&actions, sv[1], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, sv[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
  std::vector<std::string> argv_strings{program};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(sv[1]);
  if (rc != 0) {
    ::close(sv[0]);
    throw Error(program + ": cannot be started (" + std::strerror(rc) + ")");
  }
  ChildProcess child;
  child.pid_ = pid;
  child.fd_ = sv[0];
  return child;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), fd_(std::exchange(other.fd_, -1)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (running()) stop();
    pid_ = std::exchange(other.pid_, -1);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (running()) stop();
}

std::string ChildProcess::kill_and_reap(std::chrono::milliseconds grace) {
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
  if (pid_ <= 0) return "was not running";
  ::kill(pid_, SIGKILL);
  int status = 0;
  const pid_t pid = std::exchange(pid_, -1);
  if (wait_for(pid, status, grace) == pid) return describe_exit(status);
  // Stuck in the kernel (a read from a stalled network file system): it ends when that returns,
  // and stays our zombie until then or until we exit; nothing waits for it.
  return "was killed but had not ended " + std::to_string(grace.count()) +
         " ms later (stuck in the kernel, e.g. reading from a stalled file system)";
}

void ChildProcess::close_socket() {
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
}

std::string ChildProcess::stop(std::chrono::milliseconds grace) {
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
  if (pid_ <= 0) return "was not running";
  int status = 0;
  if (wait_for(pid_, status, grace) == pid_) {
    pid_ = -1;
    return describe_exit(status);
  }
  return kill_and_reap();
}

}  // namespace zsm
