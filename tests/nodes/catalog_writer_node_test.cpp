#include "nodes/catalog_writer_node.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

IntervalOutcome good(const std::string& id, std::size_t frames) {
  IntervalOutcome o;
  o.kind = IntervalOutcome::Kind::kCatalogued;
  o.interval.interval_id = id;
  o.interval.speaker = "conan";
  o.interval.split = "train";
  o.interval.path = "/c/" + id + ".h5";
  o.interval.frames = frames;
  o.interval.covered_frames = frames;
  o.interval.content_hash = "h" + id;
  o.notes = {"missing key text/bert"};
  return o;
}

IntervalOutcome failed(const std::string& id) {
  IntervalOutcome o;
  o.kind = IntervalOutcome::Kind::kFailed;
  o.failure = {id, "conan", "/c/" + id + ".h5", "missing key pose/data"};
  return o;
}

TEST(CatalogWriterNode, WritesOneTransactionPerBatchAndKeepsTheTally) {
  testing::TempDir dir;
  Catalog catalog = Catalog::open((dir / "c.db").string());
  CatalogWriterNode writer(catalog, 10, 2);
  writer(good("1", 64));
  EXPECT_EQ(catalog.batches_written(), 0u);  // buffered
  writer(good("2", 100));
  EXPECT_EQ(catalog.batches_written(), 1u);
  EXPECT_EQ(catalog.segment_count(), 1u + 4u);
  writer(failed("3"));
  IntervalOutcome same = good("4", 64);
  same.kind = IntervalOutcome::Kind::kUnchanged;
  writer(same);  // nothing to write: not buffered
  EXPECT_EQ(catalog.batches_written(), 1u);
  writer.flush();
  EXPECT_EQ(catalog.batches_written(), 2u);
  writer.flush();  // nothing buffered: no empty transaction
  EXPECT_EQ(catalog.batches_written(), 2u);
  const auto& t = writer.tally();
  EXPECT_EQ(t.catalogued, 2u);
  EXPECT_EQ(t.unchanged, 1u);
  ASSERT_EQ(t.failures.size(), 1u);
  EXPECT_EQ(t.failures[0].interval_id, "3");
  EXPECT_EQ(t.notes.size(), 3u);  // the unchanged interval's notes are reported too
  EXPECT_EQ(t.good_ids, (std::unordered_set<std::string>{"1", "2", "4"}));
  ASSERT_EQ(catalog.failures().size(), 1u);
}

TEST(CatalogWriterNode, AFileThatTurnsBadLeavesTheCatalog) {
  testing::TempDir dir;
  Catalog catalog = Catalog::open((dir / "c.db").string());
  {
    CatalogWriterNode writer(catalog, 10, 8);
    writer(good("1", 64));
    writer.flush();
  }
  EXPECT_EQ(catalog.intervals().size(), 1u);
  CatalogWriterNode writer(catalog, 10, 8);
  writer(failed("1"));
  writer.flush();
  EXPECT_TRUE(catalog.intervals().empty());
  EXPECT_EQ(catalog.segment_count(), 0u);
  writer(good("1", 64));  // and back once fixed: its failure is cleared
  writer.flush();
  EXPECT_EQ(catalog.intervals().size(), 1u);
  EXPECT_TRUE(catalog.failures().empty());
}

}  // namespace
}  // namespace zsm
