#include "ingest_worker/interval_worker_read_node.h"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <string>
#include <unordered_map>
#include <vector>

#include "ingest_worker/protocol.h"
#include "nodes/interval_read_node.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

const PatsWorkItem kItem{"7", "oliver", "train", "/corpus/processed/oliver/7.h5", 2.0, 8.5};

ProcessPool::Reply lost(ProcessPool::Failure failure, std::string error) {
  ProcessPool::Reply r;
  r.failure = failure;
  r.error = std::move(error);
  return r;
}

ProcessPool::Reply answered(std::string payload) {
  ProcessPool::Reply r;
  r.ok = true;
  r.payload = std::move(payload);
  return r;
}

TEST(IntervalWorkerReadNode, AReplyIsTheWorkersOutcomeOfThatFile) {
  IntervalOutcome sent = outcome_for(kItem);
  sent.kind = IntervalOutcome::Kind::kCatalogued;
  sent.interval.frames = 97;
  sent.notes = {"missing key text/bert"};
  const auto out = outcome_of_reply(kItem, answered(encode_outcome(sent)));
  EXPECT_EQ(out.kind, IntervalOutcome::Kind::kCatalogued);
  EXPECT_EQ(out.interval.frames, 97u);
  EXPECT_EQ(out.notes, sent.notes);

  // An answer about another file, or one that does not decode, fails this file.
  PatsWorkItem other = kItem;
  other.path = "/corpus/processed/oliver/8.h5";
  const auto wrong = outcome_of_reply(other, answered(encode_outcome(sent)));
  EXPECT_EQ(wrong.kind, IntervalOutcome::Kind::kFailed);
  EXPECT_EQ(wrong.failure.path, other.path);
  EXPECT_EQ(wrong.failure.reason,
            "ingest worker protocol: the answer was for /corpus/processed/oliver/7.h5, not this file; rerun ingest");
  const auto garbage = outcome_of_reply(kItem, answered("garbage"));
  EXPECT_EQ(garbage.kind, IntervalOutcome::Kind::kFailed);
  EXPECT_NE(garbage.failure.reason.find("ingest worker protocol: a reply message does not decode"), std::string::npos)
      << garbage.failure.reason;
}

TEST(IntervalWorkerReadNode, ALostReplySaysWhetherTheFileIsToBlame) {
  using Failure = ProcessPool::Failure;
  const std::string died = "its worker process ended before answering (it was killed by signal 11 (Segmentation fault))";
  for (const Failure f : {Failure::kWorkerDied, Failure::kTimedOut}) {
    const auto out = outcome_of_reply(kItem, lost(f, died));
    EXPECT_EQ(out.kind, IntervalOutcome::Kind::kFailed);
    EXPECT_EQ(out.failure.interval_id, "7");
    EXPECT_EQ(out.failure.reason, "could not be read: " + died +
                                      "; the HDF5 reader crashed or hung on this file, which is probably damaged");
  }
  const auto none = outcome_of_reply(kItem, lost(Failure::kNoWorker, "no worker was left"));
  EXPECT_EQ(none.failure.reason, "was not read: no worker was left; rerun ingest (what is catalogued is kept)");
}

TEST(IntervalWorkerReadNode, DeliversARangesOutcomesOnceInItsOrderAsTheInProcessNodeGivesThem) {
  testing::TempDir dir;
  std::vector<PatsWorkItem> items;
  for (std::uint32_t i = 0; i < 5; ++i) {
    const auto path = (dir / (std::to_string(i) + ".h5")).string();
    const std::size_t frames = 70 + 10 * i;
    write_pats_interval(path, testing::make_pats_interval(frames, i + 1));
    items.push_back({std::to_string(i), "oliver", "train", path, 0.0, static_cast<double>(frames) / 15.0});
  }
  items.push_back({"5", "oliver", "train", (dir / "absent.h5").string(), 0.0, 5.0});
  // The catalog already has item 2 as it is: unchanged.
  const auto first = IntervalReadNode(nullptr, 10)(items[2]);
  const auto& i = first.interval;
  const std::unordered_map<std::string, CatalogFileStamp> catalogued{
      {"2", {i.speaker, i.split, i.path, i.start_time, i.end_time, i.size_bytes, i.mtime_ns, i.content_hash, 10,
             i.notes}}};

  ProcessPool::Options o;
  o.program = ZSM_INGEST_WORKER_PROGRAM;
  o.workers = 2;
  o.hello = kIntervalReadHello;
  ProcessPool pool(std::move(o));
  pool.wait_until_ready();
  const IntervalWorkerReadNode node(pool, &catalogued, 10);
  std::promise<IntervalWorkerReadNode::Outcomes> delivered;
  int deliveries = 0;
  node(items, [&](IntervalWorkerReadNode::Outcomes outcomes) {
    if (++deliveries == 1) delivered.set_value(std::move(outcomes));
  });
  auto future = delivered.get_future();
  ASSERT_EQ(future.wait_for(std::chrono::seconds(120)), std::future_status::ready);  // a hang guard
  const auto outcomes = future.get();
  pool.drain();
  EXPECT_EQ(deliveries, 1);
  const IntervalReadNode in_process(&catalogued, 10);
  ASSERT_EQ(outcomes.size(), items.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto direct = in_process(items[k]);
    EXPECT_EQ(outcomes[k].kind, direct.kind) << k;
    EXPECT_EQ(outcomes[k].interval.interval_id, items[k].interval_id);
    EXPECT_EQ(outcomes[k].interval.content_hash, direct.interval.content_hash) << k;
    EXPECT_EQ(outcomes[k].interval.frames, direct.interval.frames) << k;
    EXPECT_EQ(outcomes[k].failure.reason, direct.failure.reason) << k;
    EXPECT_EQ(outcomes[k].notes, direct.notes) << k;
  }
  EXPECT_EQ(outcomes[2].kind, IntervalOutcome::Kind::kUnchanged);
  EXPECT_EQ(outcomes[5].kind, IntervalOutcome::Kind::kFailed);

  // An empty range is delivered at once.
  int empty = -1;
  node({}, [&](IntervalWorkerReadNode::Outcomes none) { empty = static_cast<int>(none.size()); });
  EXPECT_EQ(empty, 0);
}

}  // namespace
}  // namespace zsm
