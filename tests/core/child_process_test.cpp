#include "core/child_process.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "core/error.h"
#include "core/message_frames.h"

namespace zsm {
namespace {

TEST(ChildProcess, SpeaksOverOneSocketThatIsItsStandardInputAndOutput) {
  ChildProcess child = ChildProcess::spawn("/bin/cat", {});
  ASSERT_TRUE(child.running());
  ASSERT_TRUE(write_frame(child.fd(), "round trip"));  // cat copies stdin to stdout: the same socket
  FrameReader reader(child.fd());
  std::string got;
  ASSERT_EQ(reader.next(got), FrameRead::kFrame);
  EXPECT_EQ(got, "round trip");
  EXPECT_EQ(child.stop(), "exited with status 0");  // end of stream on its input: cat ends
  EXPECT_FALSE(child.running());
}

TEST(ChildProcess, SaysHowItEnded) {
  ChildProcess exits = ChildProcess::spawn("/bin/sh", {"-c", "exit 3"});
  EXPECT_EQ(exits.stop(), "exited with status 3");
  ChildProcess sleeper = ChildProcess::spawn("/bin/sleep", {"30"});
  EXPECT_NE(sleeper.kill_and_reap().find("killed by signal 9"), std::string::npos);
  // One that ignores the end of its input is killed once the grace time is over.
  ChildProcess stubborn = ChildProcess::spawn("/bin/sleep", {"30"});
  EXPECT_NE(stubborn.stop(std::chrono::milliseconds(50)).find("killed by signal 9"), std::string::npos);
}

TEST(ChildProcess, HoldsNoDescriptorOfOursButItsSocket) {
  const int ours = ::dup(STDERR_FILENO);  // not close-on-exec
  ASSERT_GE(ours, 3);
  const std::string probe = "test -e /proc/self/fd/" + std::to_string(ours) + " && echo open || echo closed";
  ChildProcess child = ChildProcess::spawn("/bin/sh", {"-c", probe});
  std::string out(64, '\0');
  ssize_t n = 0, got;
  while ((got = ::read(child.fd(), out.data() + n, out.size() - static_cast<std::size_t>(n))) > 0) n += got;
  out.resize(static_cast<std::size_t>(n));
  ::close(ours);
  EXPECT_EQ(out, "closed\n");
  EXPECT_EQ(child.stop(), "exited with status 0");
}

TEST(ChildProcess, AProgramThatCannotBeStartedIsNamed) {
  try {
    ChildProcess::spawn("/nonexistent/zsm-worker", {});
    FAIL() << "spawn of a missing program succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/zsm-worker"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
