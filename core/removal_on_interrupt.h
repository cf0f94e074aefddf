#pragma once
// A file being written that an interrupt (Ctrl-C's SIGINT, SIGTERM, SIGHUP) should not leave
// behind: while a RemovalOnInterrupt lives, those signals unlink the file and then end the process
// as the signal itself would (the same exit status for the shell). `render` guards its OUT.tmp so.
// One guard at a time per process (a second throws zsm::Error); the earlier handlers come back when
// it goes away. The handler only calls unlink, signal and raise: async-signal-safe.
#include <string>

namespace zsm {

class RemovalOnInterrupt {
 public:
  explicit RemovalOnInterrupt(const std::string& path);
  ~RemovalOnInterrupt();
  RemovalOnInterrupt(const RemovalOnInterrupt&) = delete;
  RemovalOnInterrupt& operator=(const RemovalOnInterrupt&) = delete;
};

}  // namespace zsm
