#include "storage/catalog.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <latch>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "storage/sqlite_db.h"
#include "storage/style_bank.h"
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
  iv.covered_frames = frames;
  iv.text_frames = frames;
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

// Frames without a pose split the interval: each stretch between them is cut from its own first frame.
TEST(SegmentStarts, AvoidFramesWithoutAPose) {
  EXPECT_EQ(segment_starts(100, 10, {}), segment_starts(100, 10));
  // [0, 70) holds 0; [71, 200) holds 71 .. 131.
  EXPECT_EQ(segment_starts(200, 10, {70}), (std::vector<std::size_t>{0, 71, 81, 91, 101, 111, 121, 131}));
  // A run of them, one at the start, one at the last frame, one past the end.
  EXPECT_EQ(segment_starts(200, 32, {0, 100, 101, 102, 199, 250}), (std::vector<std::size_t>{1, 33, 103, 135}));
  EXPECT_TRUE(segment_starts(127, 1, {63}).empty());  // 63 + 63 frames: no full window either side
  EXPECT_THROW(segment_starts(100, 0, {5}), Error);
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

// Two ingests started at once on a new --db: every opener creates the schema or finds it made,
// none fails (one once did, "duplicate column name: covered_frames", having read the version
// before another opener's transaction committed). Connections from threads race as processes do.
TEST(Catalog, OpenersOfOneNewCatalogAtOnceAllSucceed) {
  testing::TempDir dir;
  for (int round = 0; round < 5; ++round) {
    const std::string db = (dir / "c").string() + std::to_string(round) + ".db";
    constexpr int kOpeners = 6;
    std::latch start(kOpeners);
    std::vector<std::string> errors(kOpeners);
    std::vector<std::thread> openers;
    for (int i = 0; i < kOpeners; ++i)
      openers.emplace_back([&, i] {
        start.arrive_and_wait();
        try {
          Catalog::open(db);
        } catch (const std::exception& e) {
          errors[static_cast<std::size_t>(i)] = e.what();
        }
      });
    for (auto& t : openers) t.join();
    for (const auto& e : errors) EXPECT_EQ(e, "") << db;
    EXPECT_EQ(Catalog::open_read_only(db).meta("schema_version"), std::to_string(kCatalogSchemaVersion));
  }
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
  try {  // a folder given for the file: said so, not SQLite's "unable to open database file"
    Catalog::open(dir.str());
    ADD_FAILURE() << "a folder opened as a catalog";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("is a folder, not an SQLite database: give a file name in it"), std::string::npos) << e.problem();
  }
  // A style bank given as the catalog: said so (it was taken for an old catalog to migrate, and the
  // advice was to ingest into the bank), and the bank is left as it was.
  const auto bank_path = (dir / "bank.db").string();
  StyleBank::open(bank_path).put_speakers({"0123456789abcdef0123456789abcdef", "text,speech,pose", 2},
                                          {{"a", "seen", "catalog", 1, {{"iv", "train", 0, {1.f, 0.f}}}}});
  for (bool read_only : {true, false}) {
    try {
      if (read_only) Catalog::open_read_only(bank_path);
      else Catalog::open(bank_path);
      ADD_FAILURE() << "a bank opened as a catalog";
    } catch (const InputError& e) {
      EXPECT_NE(e.problem().find("is a style bank, not a catalog"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(StyleBank::open_read_only(bank_path).speaker("a"));
}

TEST(CatalogPaths, PathInCorpusIsRelativeUnderTheRootAbsoluteElsewhere) {
  EXPECT_EQ(path_in_corpus("/data/pats", "/data/pats/processed/bee/1.h5"), "processed/bee/1.h5");
  EXPECT_EQ(path_in_corpus("/data/pats/", "/data/pats/./processed/bee/1.h5"), "processed/bee/1.h5");
  EXPECT_EQ(path_in_corpus("/data/pats", "/data/other/1.h5"), "/data/other/1.h5");
  EXPECT_EQ(path_in_corpus("/data/pats", "/data/pats_2/1.h5"), "/data/pats_2/1.h5");
}

TEST(CatalogPaths, StoredRelativeToTheRootAndResolvedAgainstIt) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "corpus");
  const auto db = (dir / "c.db").string();
  {
    Catalog c = Catalog::open(db);
    c.begin_ingest((dir / "corpus").string());
    CatalogBatch batch;
    auto iv = make_interval("1", "bee", "train", 100);
    iv.path = (dir / "corpus" / "processed" / "bee" / "1.h5").string();
    batch.intervals = {iv};
    batch.failures = {{"2", "bee", (dir / "corpus" / "processed" / "bee" / "2.h5").string(), "broken"}};
    c.write_batch(batch, 10);
  }
  Catalog c = Catalog::open_read_only(db);
  ASSERT_EQ(c.intervals().size(), 1u);
  EXPECT_EQ(c.intervals()[0].path, "processed/bee/1.h5");
  EXPECT_EQ(c.failures()[0].path, "processed/bee/2.h5");
  EXPECT_EQ(c.resolve_path("processed/bee/1.h5"), (dir / "corpus" / "processed" / "bee" / "1.h5").string());
  EXPECT_EQ(c.meta("corpus_root_from_catalog"), "corpus");
  // --corpus-root wins; a root that is gone (and not beside the catalog) is named with the way out.
  std::filesystem::create_directories(dir / "elsewhere");
  c.set_corpus_root((dir / "elsewhere").string());
  EXPECT_EQ(c.resolve_path("processed/bee/1.h5"), (dir / "elsewhere" / "processed" / "bee" / "1.h5").string());
  c.set_corpus_root("");
  std::filesystem::rename(dir / "corpus", dir / "gone");
  try {
    c.resolve_path("processed/bee/1.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "corpus").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--corpus-root"), std::string::npos) << e.what();
  }
}

TEST(CatalogPaths, WithTextSelectsTheSegmentsTextCovers) {
  testing::TempDir dir;
  Catalog c = Catalog::open((dir / "c.db").string());
  CatalogBatch batch;
  auto partly = make_interval("1", "bee", "train", 150);
  partly.text_frames = 100;  // segments at 0, 10, ..., 80; text covers those ending by frame 100
  auto none = make_interval("2", "bee", "train", 100);
  none.text_frames = 0;
  none.has_bert = false;
  batch.intervals = {partly, none};
  c.write_batch(batch, 10);
  EXPECT_EQ(c.segments().size(), 9u + 4u);
  CatalogFilter f;
  f.with_text = true;
  const auto with_text = c.segments(f);
  ASSERT_EQ(with_text.size(), 4u);  // 0, 10, 20, 30 (+ 64 <= 100)
  for (const auto& seg : with_text) EXPECT_TRUE(seg.text_covered);
  EXPECT_EQ(c.intervals(f).size(), 1u);
}

// A catalog as version 1 wrote it: the interval path as ingest's command line gave it, relative to
// the folder ingest ran in, and an absolute corpus_root.
void write_version_1_catalog(const std::string& db, const std::string& root, const std::string& path) {
  SqliteDb raw(db, SqliteDb::Mode::kReadWriteCreate);
  raw.exec(R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE speakers (speaker TEXT PRIMARY KEY);
CREATE TABLE intervals (interval_id TEXT PRIMARY KEY, speaker TEXT NOT NULL REFERENCES speakers(speaker),
  split TEXT NOT NULL, start_time REAL NOT NULL, end_time REAL NOT NULL, frames INTEGER NOT NULL,
  has_pose INTEGER NOT NULL, has_log_mel_400 INTEGER NOT NULL, has_log_mel_512 INTEGER NOT NULL,
  has_bert INTEGER NOT NULL, has_tokens INTEGER NOT NULL, path TEXT NOT NULL, size_bytes INTEGER NOT NULL,
  mtime_ns INTEGER NOT NULL, content_hash TEXT NOT NULL, hop INTEGER NOT NULL, notes TEXT NOT NULL DEFAULT '');
CREATE TABLE segments (segment_id INTEGER PRIMARY KEY, interval_id TEXT NOT NULL REFERENCES intervals(interval_id)
  ON DELETE CASCADE, first_frame INTEGER NOT NULL, length INTEGER NOT NULL, UNIQUE (interval_id, first_frame));
CREATE TABLE failures (path TEXT NOT NULL, interval_id TEXT NOT NULL, speaker TEXT NOT NULL, reason TEXT NOT NULL);
PRAGMA user_version = 1;
INSERT INTO meta VALUES ('schema_version', '1');
INSERT INTO speakers VALUES ('bee');
)sql");
  raw.prepare("INSERT INTO meta VALUES ('corpus_root', ?)").bind(1, root).run();
  raw.prepare("INSERT INTO intervals VALUES ('1', 'bee', 'train', 0, 10, 150, 1, 1, 0, 1, 1, ?, 1, 1, 'h', 10, '')")
      .bind(1, path)
      .run();
  raw.exec("INSERT INTO segments(interval_id, first_frame, length) VALUES ('1', 0, 64)");
}

TEST(CatalogPaths, AVersion1CatalogIsMigratedOnOpen) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "out" / "corpus");
  const auto db = (dir / "out" / "catalog.db").string();
  write_version_1_catalog(db, (dir / "out" / "corpus").string(), "out/corpus/processed/bee/1.h5");
  const Catalog c = Catalog::open_read_only(db);  // migrates in place, through version 2 to 3
  EXPECT_EQ(c.meta("schema_version"), std::to_string(kCatalogSchemaVersion));
  const auto intervals = c.intervals();
  ASSERT_EQ(intervals.size(), 1u);
  EXPECT_EQ(intervals[0].path, "processed/bee/1.h5");
  EXPECT_EQ(intervals[0].covered_frames, 150u);
  EXPECT_EQ(intervals[0].text_frames, 150u);
  EXPECT_EQ(c.resolve_path(intervals[0].path), (dir / "out" / "corpus" / "processed" / "bee" / "1.h5").string());
  // Version 3: the segment's id is its name's (it was row 1), and no ingest record until the next
  // ingest writes one (so `catalog merge` refuses it, saying to re-run ingest).
  ASSERT_EQ(c.segments().size(), 1u);
  EXPECT_EQ(c.segments()[0].segment_id, segment_row_id("1", 0));
  EXPECT_NE(c.segments()[0].segment_id, 1);
  EXPECT_FALSE(c.ingest_record());
}

TEST(CatalogPaths, AVersion1CatalogWhosePathsCannotBeRecoveredIsRefusedWithTheWayOut) {
  testing::TempDir dir;
  const auto db = (dir / "catalog.db").string();
  write_version_1_catalog(db, "/nowhere/corpus", "somewhere/odd.h5");
  try {
    Catalog::open_read_only(db);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zsm-pipeline ingest ROOT --db " + db), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
