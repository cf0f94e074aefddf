#include "ingest_worker/protocol.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace zsm {
namespace {

TEST(IngestWorkerProtocol, ARequestComesBackFieldForFieldWithAndWithoutAStamp) {
  IntervalReadRequest r;
  r.item = {"123", "oliver", "dev", "/corpus/processed/oliver/123.h5", 12.5, 23.25};
  r.hop = 7;
  auto back = decode_request(encode_request(r));
  EXPECT_EQ(back.item.interval_id, "123");
  EXPECT_EQ(back.item.speaker, "oliver");
  EXPECT_EQ(back.item.split, "dev");
  EXPECT_EQ(back.item.path, r.item.path);
  EXPECT_EQ(back.item.start_time, 12.5);
  EXPECT_EQ(back.item.end_time, 23.25);
  EXPECT_EQ(back.hop, 7u);
  EXPECT_FALSE(back.stamp);

  r.stamp = CatalogFileStamp{"oliver", "dev", r.item.path, 12.5, 23.25, 1644928, 1765500000123456789LL,
                             "0123456789abcdef0123456789abcdef", 10, "missing key text/bert"};
  back = decode_request(encode_request(r));
  ASSERT_TRUE(back.stamp);
  EXPECT_EQ(back.stamp->size_bytes, 1644928u);
  EXPECT_EQ(back.stamp->mtime_ns, 1765500000123456789LL);  // ns mtimes need all 64 bits
  EXPECT_EQ(back.stamp->content_hash, r.stamp->content_hash);
  EXPECT_EQ(back.stamp->hop, 10u);
  EXPECT_EQ(back.stamp->notes, "missing key text/bert");
}

TEST(IngestWorkerProtocol, AnOutcomeComesBackForEachKind) {
  IntervalOutcome o;
  o.kind = IntervalOutcome::Kind::kCatalogued;
  o.interval.interval_id = "9";
  o.interval.frames = 161;
  o.interval.covered_frames = 150;
  o.interval.text_frames = 97;
  o.interval.has_pose = o.interval.has_log_mel_400 = o.interval.has_tokens = true;
  o.interval.has_bert = false;
  o.interval.size_bytes = 42;
  o.interval.mtime_ns = -5;
  o.interval.notes = "missing key text/bert";
  o.notes = {"missing key text/bert"};
  auto back = decode_outcome(encode_outcome(o));
  EXPECT_EQ(back.kind, IntervalOutcome::Kind::kCatalogued);
  EXPECT_EQ(back.interval.frames, 161u);
  EXPECT_EQ(back.interval.covered_frames, 150u);
  EXPECT_EQ(back.interval.text_frames, 97u);
  EXPECT_TRUE(back.interval.has_pose && back.interval.has_log_mel_400 && back.interval.has_tokens);
  EXPECT_FALSE(back.interval.has_bert || back.interval.has_log_mel_512);
  EXPECT_EQ(back.interval.mtime_ns, -5);
  EXPECT_EQ(back.notes, o.notes);

  const auto failed = failed_outcome({"7", "bee", "train", "/x/7.h5", 0, 5}, "read_validate", "missing key pose/data");
  back = decode_outcome(encode_outcome(failed));
  EXPECT_EQ(back.kind, IntervalOutcome::Kind::kFailed);
  EXPECT_EQ(back.failure.interval_id, "7");
  EXPECT_EQ(back.failure.path, "/x/7.h5");
  EXPECT_EQ(back.failure.reason, "missing key pose/data");
  EXPECT_EQ(back.failure.stage, "read_validate");
  EXPECT_EQ(back.interval.speaker, "bee");

  o.kind = IntervalOutcome::Kind::kUnchanged;
  EXPECT_EQ(decode_outcome(encode_outcome(o)).kind, IntervalOutcome::Kind::kUnchanged);
}

TEST(IngestWorkerProtocol, BytesThatAreNotAMessageSaySo) {
  EXPECT_THROW(decode_request("not msgpack at all"), Error);
  EXPECT_THROW(decode_outcome(encode_request({})), Error);  // a request is not an outcome
  try {
    decode_outcome("\x81\xa4kind\x07");  // {"kind": 7} and nothing else
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ingest worker protocol"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
