// A worker for the process-pool tests: says hello (argv[1], or "fake hello"), then answers each
// request frame "x" with "echo:x", except that "crash" raises SIGSEGV, "hang" waits forever, "exit"
// exits with status 3, "garbage" answers with a frame header announcing 1 GB, "twice" answers
// twice, "partial" sends part of a frame and then nothing, "late-extra" answers and 100 ms later
// answers again, "pid" answers with its process id. With argv[1] == "--no-hello" it exits at once.
// With "--all-but-first-slow PATH" the first of several started with the same PATH says hello at
// once, the others create PATH.slow.PID and say hello after 30 s.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "core/message_frames.h"

#if defined(__SANITIZE_ADDRESS__)
#define ZSM_FAKE_WORKER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ZSM_FAKE_WORKER_ASAN 1
#endif
#endif
#ifdef ZSM_FAKE_WORKER_ASAN
// Under AddressSanitizer (scripts/sanitize.sh): "crash" must kill this process with SIGSEGV, as
// the pool tests expect, not end in ASan's SEGV report and its exit code. Turned off for this
// program alone; ASAN_OPTIONS from the environment still override it.
extern "C" const char* __asan_default_options() { return "handle_segv=0"; }
#endif

int main(int argc, char** argv) {
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // the crashes are on purpose: no core files
  if (argc > 1 && std::strcmp(argv[1], "--no-hello") == 0) return 4;
  if (argc > 2 && std::strcmp(argv[1], "--all-but-first-slow") == 0) {
    const int first = ::open(argv[2], O_CREAT | O_EXCL | O_WRONLY, 0644);  // only one can create it
    if (first < 0) {
      // The slow ones leave their pid beside it (PATH.slow.PID), so a test can see them stopped.
      const std::string mark = std::string(argv[2]) + ".slow." + std::to_string(::getpid());
      const int fd = ::open(mark.c_str(), O_CREAT | O_WRONLY, 0644);
      if (fd >= 0) ::close(fd);
      ::sleep(30);
    } else {
      ::close(first);
    }
  }
  const bool own_hello = argc > 1 && argv[1][0] != '-';
  if (!zsm::write_frame(STDOUT_FILENO, own_hello ? argv[1] : "fake hello")) return 1;
  zsm::FrameReader requests(STDIN_FILENO);
  std::string request;
  while (requests.next(request) == zsm::FrameRead::kFrame) {
    if (request == "crash") raise(SIGSEGV);
    if (request == "hang") pause();
    if (request == "exit") _exit(3);
    if (request == "garbage") {
      const char header[4] = {0, 0, 0, 0x40};
      (void)!write(STDOUT_FILENO, header, sizeof header);
      continue;
    }
    if (request == "pid") {
      if (!zsm::write_frame(STDOUT_FILENO, std::to_string(::getpid()))) return 1;
      continue;
    }
    if (request == "partial") {  // a header announcing 100 bytes, 2 of them, then silence
      const char bytes[6] = {100, 0, 0, 0, 'e', 'c'};
      (void)!write(STDOUT_FILENO, bytes, sizeof bytes);
      pause();
    }
    if (request == "late-extra") {  // the answer, then an answer to nothing 100 ms later
      zsm::write_frame(STDOUT_FILENO, "echo:" + request);
      ::usleep(100'000);
      zsm::write_frame(STDOUT_FILENO, "echo:nothing");
      continue;
    }
    if (request == "twice") {  // both answers in one write, so they arrive together
      const std::string one("\x0a\0\0\0echo:twice", 14);
      const std::string both = one + one;
      (void)!write(STDOUT_FILENO, both.data(), both.size());
      continue;
    }
    if (!zsm::write_frame(STDOUT_FILENO, "echo:" + request)) return 1;
  }
  return 0;
}
