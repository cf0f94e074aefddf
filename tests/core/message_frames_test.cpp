#include "core/message_frames.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <thread>

namespace zsm {
namespace {

struct SocketPair {
  int a = -1, b = -1;
  SocketPair() {
    int sv[2];
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
    a = sv[0];
    b = sv[1];
  }
  ~SocketPair() {
    if (a >= 0) ::close(a);
    if (b >= 0) ::close(b);
  }
  void close_a() { ::close(a), a = -1; }
};

TEST(MessageFrames, FramesArriveWholeAndInOrderAlsoWhenOneReadBringsSeveral) {
  SocketPair s;
  const std::string big(200'000, 'x');  // larger than one read's chunk
  ASSERT_TRUE(write_frame(s.a, "one"));
  ASSERT_TRUE(write_frame(s.a, ""));
  ASSERT_TRUE(write_frame(s.a, std::string("t\0o", 3)));
  s.close_a();  // (the big one goes in a thread: it does not fit the socket buffer)
  FrameReader reader(s.b);
  std::string got;
  ASSERT_EQ(reader.next(got), FrameRead::kFrame);
  EXPECT_EQ(got, "one");
  EXPECT_TRUE(reader.has_frame());  // the other two came with the first read
  ASSERT_EQ(reader.next(got), FrameRead::kFrame);
  EXPECT_EQ(got, "");
  ASSERT_EQ(reader.next(got), FrameRead::kFrame);
  EXPECT_EQ(got, std::string("t\0o", 3));
  EXPECT_FALSE(reader.has_frame());
  EXPECT_EQ(reader.next(got), FrameRead::kEndOfStream);

  SocketPair t;
  std::thread writer([&] { EXPECT_TRUE(write_frame(t.a, big)); });
  FrameReader big_reader(t.b);
  ASSERT_EQ(big_reader.next(got), FrameRead::kFrame);
  writer.join();
  EXPECT_EQ(got, big);
}

TEST(MessageFrames, AStreamThatEndsInsideAFrameOrAnnouncesTooMuchIsBroken) {
  {
    SocketPair s;
    const char partial[6] = {10, 0, 0, 0, 'a', 'b'};  // announces 10 bytes, sends 2
    ASSERT_EQ(::write(s.a, partial, sizeof partial), 6);
    s.close_a();
    FrameReader reader(s.b);
    std::string got, problem;
    EXPECT_EQ(reader.next(got, &problem), FrameRead::kBroken);
    EXPECT_NE(problem.find("ended inside a frame"), std::string::npos) << problem;
  }
  {
    SocketPair s;
    const char header[4] = {0, 0, 0, 0x7f};  // ~2 GB
    ASSERT_EQ(::write(s.a, header, sizeof header), 4);
    FrameReader reader(s.b);
    std::string got, problem;
    EXPECT_EQ(reader.next(got, &problem), FrameRead::kBroken);
    EXPECT_NE(problem.find("not our protocol"), std::string::npos) << problem;
  }
}

TEST(MessageFrames, APeerThatDiesWithOurFramesUnreadEndsTheStreamBetweenFrames) {
  SocketPair s;
  ASSERT_TRUE(write_frame(s.a, "last words"));
  ASSERT_TRUE(write_frame(s.b, "never read"));  // left in a's queue: closing a resets the connection
  s.close_a();
  FrameReader reader(s.b);
  std::string got, problem;
  ASSERT_EQ(reader.next(got, &problem), FrameRead::kFrame) << problem;
  EXPECT_EQ(got, "last words");
  EXPECT_EQ(reader.next(got, &problem), FrameRead::kEndOfStream) << problem;
}

TEST(MessageFrames, WritingToAClosedPeerFailsInsteadOfRaisingSigpipe) {
  SocketPair s;
  ::close(s.b);
  s.b = -1;
  EXPECT_FALSE(write_frame(s.a, "anyone?"));  // with SIGPIPE this test process would die
}

}  // namespace
}  // namespace zsm
