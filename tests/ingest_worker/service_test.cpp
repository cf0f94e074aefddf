#include "ingest_worker/service.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "core/message_frames.h"
#include "ingest_worker/protocol.h"
#include "nodes/interval_read_node.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

// The service on one end of a socket pair, in a thread; the test speaks to the other end.
struct Served {
  int ours = -1, theirs = -1;
  int status = -1;
  std::thread thread;
  Served() {
    int sv[2];
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
    ours = sv[0];
    theirs = sv[1];
    thread = std::thread([this] { status = serve_interval_reads(theirs, theirs); });
  }
  int finish() {
    ::shutdown(ours, SHUT_WR);  // end of requests
    thread.join();
    ::close(ours);
    ::close(theirs);
    return status;
  }
};

TEST(IngestWorkerService, SaysHelloThenAnswersEachRequestAsTheNodeWould) {
  testing::TempDir dir;
  const auto good = (dir / "7.h5").string();
  write_pats_interval(good, testing::make_pats_interval(100, 1));
  const PatsWorkItem item{"7", "oliver", "train", good, 2.0, 2.0 + 100 / 15.0};
  const PatsWorkItem missing{"8", "oliver", "train", (dir / "8.h5").string(), 0, 5};

  Served s;
  FrameReader replies(s.ours);
  std::string frame;
  ASSERT_EQ(replies.next(frame), FrameRead::kFrame);
  EXPECT_EQ(frame, kIntervalReadHello);

  ASSERT_TRUE(write_frame(s.ours, encode_request({item, std::nullopt, 10})));
  ASSERT_TRUE(write_frame(s.ours, encode_request({missing, std::nullopt, 10})));
  ASSERT_EQ(replies.next(frame), FrameRead::kFrame);
  const auto first = decode_outcome(frame);
  const auto direct = IntervalReadNode(nullptr, 10)(item);
  EXPECT_EQ(first.kind, IntervalOutcome::Kind::kCatalogued) << first.failure.reason;
  EXPECT_EQ(first.interval.content_hash, direct.interval.content_hash);
  EXPECT_EQ(first.interval.frames, direct.interval.frames);
  EXPECT_EQ(first.interval.mtime_ns, direct.interval.mtime_ns);
  ASSERT_EQ(replies.next(frame), FrameRead::kFrame);
  const auto second = decode_outcome(frame);
  EXPECT_EQ(second.kind, IntervalOutcome::Kind::kFailed);
  EXPECT_EQ(second.failure.reason, IntervalReadNode(nullptr, 10)(missing).failure.reason);

  // With the catalog's stamp of the same file, it is unchanged.
  CatalogFileStamp stamp{"oliver", "train", good, item.start_time, item.end_time, first.interval.size_bytes,
                         first.interval.mtime_ns, first.interval.content_hash, 10, ""};
  ASSERT_TRUE(write_frame(s.ours, encode_request({item, stamp, 10})));
  ASSERT_EQ(replies.next(frame), FrameRead::kFrame);
  EXPECT_EQ(decode_outcome(frame).kind, IntervalOutcome::Kind::kUnchanged);
  EXPECT_EQ(s.finish(), 0);
}

TEST(IngestWorkerService, ARequestThatDoesNotDecodeEndsTheServiceWithStatus1) {
  Served s;
  FrameReader replies(s.ours);
  std::string frame;
  ASSERT_EQ(replies.next(frame), FrameRead::kFrame);
  ASSERT_TRUE(write_frame(s.ours, "garbage"));
  EXPECT_EQ(s.finish(), 1);
}

}  // namespace
}  // namespace zsm
