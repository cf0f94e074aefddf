#include "storage/catalog.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "storage/sqlite_db.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

CatalogInterval make_interval(const std::string& id, const std::string& speaker, const std::string& split,
                              std::size_t frames) {
  CatalogInterval iv;
  iv.interval_id = id;
  iv.speaker = speaker;
  iv.split = split;
  iv.path = "/corpus/processed/" + speaker + "/" + id + ".h5";
  iv.frames = frames;
  iv.start_time = 1.0;
  iv.end_time = 1.0 + static_cast<double>(frames) / 15.0;
  iv.has_pose = iv.has_log_mel_400 = true;
  iv.content_hash = "hash-" + id;
  iv.size_bytes = 1000;
  iv.mtime_ns = 42;
  return iv;
}

TEST(SegmentStarts, CutsFullWindowsOnly) {
  EXPECT_TRUE(segment_starts(63, 10).empty());
  EXPECT_EQ(segment_starts(64, 10), (std::vector<std::size_t>{0}));
  // 30 + 64 = 94 <= 100, 40 + 64 = 104 > 100.
  EXPECT_EQ(segment_starts(100, 10), (std::vector<std::size_t>{0, 10, 20, 30}));
  EXPECT_EQ(segment_starts(128, 64), (std::vector<std::size_t>{0, 64}));
  EXPECT_THROW(segment_starts(100, 0), Error);
}

TEST(Catalog, CreatesSchemaAndKeepsMeta) {
  testing::TempDir dir;
  const auto db = (dir / "c.db").string();
  {
    Catalog c = Catalog::open(db);
    EXPECT_EQ(c.meta("schema_version"), std::to_string(kCatalogSchemaVersion));
    EXPECT_FALSE(c.meta("corpus_root"));
    c.set_meta("corpus_root", "/data/pats");
  }
  const Catalog again = Catalog::open_read_only(db);
  EXPECT_EQ(again.meta("corpus_root"), "/data/pats");
  SqliteDb raw(db, SqliteDb::Mode::kReadOnly);
  EXPECT_EQ(raw.query_text("PRAGMA journal_mode"), "wal");
}

TEST(Catalog, WritesIntervalsWithTheirSegmentsAndFilters) {
  testing::TempDir dir;
  Catalog c = Catalog::open((dir / "c.db").string());
  CatalogBatch batch;
  batch.intervals = {make_interval("1", "oliver", "train", 100), make_interval("2", "oliver", "dev", 64),
                     make_interval("3", "bee", "train", 63)};
  c.write_batch(batch, 10);
  EXPECT_EQ(c.batches_written(), 1u);
  EXPECT_EQ(c.speakers(), (std::vector<std::string>{"bee", "oliver"}));
  EXPECT_EQ(c.intervals().size(), 3u);
  const auto segs = c.segments();
  ASSERT_EQ(segs.size(), 5u);  // 4 + 1 + 0
  EXPECT_EQ(c.segment_count(), 5u);
  for (const auto& s : segs) {
    EXPECT_EQ(s.speaker, "oliver");
    EXPECT_EQ(s.length, kSegmentFrames);
    EXPECT_FALSE(s.path.empty());
  }
  EXPECT_EQ(c.segments({{"dev"}, {}}).size(), 1u);
  EXPECT_EQ(c.segments({{}, {"bee"}}).size(), 0u);
  const auto train = c.intervals({{"train"}, {}});
  ASSERT_EQ(train.size(), 2u);
  EXPECT_EQ(train[0].interval_id, "3");  // ordered by speaker, id
  EXPECT_EQ(train[1].content_hash, "hash-1");
  EXPECT_EQ(train[1].frames, 100u);
  EXPECT_TRUE(train[1].has_pose);
  EXPECT_FALSE(train[1].has_bert);
  EXPECT_EQ(c.intervals({{"train"}, {"oliver"}}).size(), 1u);

  const auto stamps = c.file_stamps();
  ASSERT_EQ(stamps.count("1"), 1u);
  EXPECT_EQ(stamps.at("1").hop, 10u);
  EXPECT_EQ(stamps.at("1").mtime_ns, 42);
}

TEST(Catalog, RewriteWithAnotherHopRecutsAndRemovalTakesSegments) {
  testing::TempDir dir;
  Catalog c = Catalog::open((dir / "c.db").string());
  CatalogBatch batch;
  batch.intervals = {make_interval("1", "oliver", "train", 128)};
  c.write_batch(batch, 10);
  EXPECT_EQ(c.segment_count(), 7u);  // 0..60
  c.write_batch(batch, 64);
  EXPECT_EQ(c.segment_count(), 2u);
  CatalogBatch removal;
  removal.remove_interval_ids = {"1"};
  removal.failures = {{"1", "oliver", "/x/1.h5", "missing key pose/normalize"}};
  c.write_batch(removal, 64);
  EXPECT_EQ(c.segment_count(), 0u);
  EXPECT_TRUE(c.intervals().empty());
  ASSERT_EQ(c.failures().size(), 1u);
  EXPECT_EQ(c.failures()[0].reason, "missing key pose/normalize");
}

TEST(Catalog, FinishIngestDropsStaleIntervalsAndReplacesFailures) {
  testing::TempDir dir;
  Catalog c = Catalog::open((dir / "c.db").string());
  CatalogBatch batch;
  batch.intervals = {make_interval("1", "oliver", "train", 64), make_interval("2", "bee", "train", 64)};
  batch.failures = {{"9", "bee", "/x/9.h5", "old failure"}};
  c.write_batch(batch, 10);
  c.finish_ingest({"1"}, {{"8", "oliver", "/x/8.h5", "new failure"}}, {{"hop", "10"}});
  ASSERT_EQ(c.intervals().size(), 1u);
  EXPECT_EQ(c.intervals()[0].interval_id, "1");
  EXPECT_EQ(c.speakers(), (std::vector<std::string>{"oliver"}));
  ASSERT_EQ(c.failures().size(), 1u);
  EXPECT_EQ(c.failures()[0].interval_id, "8");
  EXPECT_EQ(c.meta("hop"), "10");
}

TEST(Catalog, ReadOnlyOpenRejectsMissingAndForeignFiles) {
  testing::TempDir dir;
  EXPECT_THROW(Catalog::open_read_only((dir / "none.db").string()), InputError);
  const auto text = (dir / "text.db").string();
  std::ofstream(text) << "not a database at all, just some text that is long enough to matter\n";
  EXPECT_THROW(Catalog::open_read_only(text), InputError);
  const auto other = (dir / "other.db").string();
  {
    SqliteDb db(other, SqliteDb::Mode::kReadWriteCreate);
    db.exec("CREATE TABLE t(x)");
  }
  EXPECT_THROW(Catalog::open_read_only(other), InputError);
  EXPECT_THROW(Catalog::open(other), InputError);
  EXPECT_THROW(Catalog::open((dir / "no_such_folder" / "c.db").string()), InputError);
}

}  // namespace
}  // namespace zsm
