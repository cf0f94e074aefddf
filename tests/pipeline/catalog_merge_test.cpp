// `catalog merge` of `ingest --shard I/N` catalogs (storage/catalog_merge.h) against a
// single-process ingest of the same corpus: the same content for N = 1, 2, 3, and every refusal.
#include "storage/catalog_merge.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "pipeline/ingest_graph.h"
#include "storage/pats_h5.h"
#include "storage/sqlite_db.h"
#include "tests/support/catalog_content.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/input_error_message.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// Read in threads: how the files are read does not change a catalog (IngestGraph tests it), and
// worker processes would only add their start-up to every one of the many ingests here.
IngestOptions options(const std::string& root, const std::string& db, WorkShard shard = {}, std::size_t jobs = 2) {
  IngestOptions o;
  o.read_in = IngestOptions::ReadIn::kThreads;
  o.root = root;
  o.db_path = db;
  o.jobs = jobs;
  o.batch_size = 3;
  o.progress = false;
  o.shard = shard;
  return o;
}

// The N shard catalogs of `root` in `dir`, each ingested on its own.
std::vector<std::string> ingest_shards(const testing::TempDir& dir, const std::string& root, std::size_t n,
                                       const std::string& prefix = "shard") {
  std::vector<std::string> dbs;
  for (std::size_t i = 0; i < n; ++i) {
    dbs.push_back((dir / (prefix + std::to_string(i) + "of" + std::to_string(n) + ".db")).string());
    run_pats_ingest(options(root, dbs.back(), WorkShard{i, n}, 1 + i % 2));
  }
  return dbs;
}

using testing::input_error_message;

class CatalogMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::write_mixed_pats_corpus(root_);
    run_pats_ingest(options(root_, single_));
  }
  testing::TempDir dir_;
  const std::string root_ = (dir_ / "pats").string();
  const std::string single_ = (dir_ / "single.db").string();
};

TEST_F(CatalogMerge, MergedShardsHoldWhatASingleIngestWritesWhateverN) {
  const std::string expected = testing::catalog_content(single_);
  ASSERT_NE(expected.find("segment "), std::string::npos);
  ASSERT_NE(expected.find("failure "), std::string::npos);  // nan, truncated, gone, orphan
  for (const std::size_t n : {1u, 2u, 3u}) {
    const auto shards = ingest_shards(dir_, root_, n);
    std::size_t intervals = 0;
    for (const auto& db : shards) intervals += Catalog::open_read_only(db).intervals().size();
    EXPECT_EQ(intervals, 8u) << n;
    const auto out = (dir_ / ("merged" + std::to_string(n) + ".db")).string();
    const auto r = merge_catalog_shards(shards, out);
    EXPECT_EQ(r.shards, n);
    EXPECT_EQ(r.intervals, 8u);
    EXPECT_EQ(r.failures, 4u);
    EXPECT_EQ(testing::catalog_content(out), expected) << "N = " << n;
    const Catalog merged = Catalog::open_read_only(out);
    EXPECT_EQ(merged.meta("ingest_state"), kIngestStateComplete);
    EXPECT_EQ(merged.ingest_record()->shard, "0/1");
    EXPECT_EQ(merged.ingest_record()->corpus_listing, Catalog::open_read_only(single_).ingest_record()->corpus_listing);
  }
  // The shards of a bigger N hold fewer intervals each, and not all in one.
  for (const auto& db : ingest_shards(dir_, root_, 3)) EXPECT_LT(Catalog::open_read_only(db).intervals().size(), 8u) << db;
}

TEST_F(CatalogMerge, AShardKilledAndRerunCompletesAndOnlyThenMerges) {
  auto shards = ingest_shards(dir_, root_, 2);
  // What a kill leaves: the run began (ingest_state running) and did not finish.
  Catalog::open(shards[1]).begin_ingest(root_, {"1/2", "x", "hop=10"});
  const auto out = (dir_ / "merged.db").string();
  const auto message = input_error_message([&] { merge_catalog_shards(shards, out); });
  EXPECT_NE(message.find(shards[1] + ": is an incomplete shard"), std::string::npos) << message;
  EXPECT_NE(message.find("--shard 1/2"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
  run_pats_ingest(options(root_, shards[1], WorkShard{1, 2}));
  merge_catalog_shards(shards, out);
  EXPECT_EQ(testing::catalog_content(out), testing::catalog_content(single_));
}

TEST_F(CatalogMerge, RefusesAShardTwiceAMissingShardAndShardsOfAnotherIngest) {
  const auto shards = ingest_shards(dir_, root_, 3);
  const auto out = (dir_ / "merged.db").string();
  const auto refused = [&](const std::vector<std::string>& inputs, const std::string& file, const std::string& text) {
    const auto message = input_error_message([&] { merge_catalog_shards(inputs, out); });
    EXPECT_NE(message.find(file + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(out)) << message;
  };
  // The same file twice, and a copy of a shard under another name.
  refused({shards[0], shards[1], shards[2], shards[1]}, shards[1], "is shard 1/3, which " + shards[1] + " is too");
  const auto copy = (dir_ / "copy.db").string();
  fs::copy_file(shards[2], copy);
  refused({shards[0], shards[1], shards[2], copy}, copy, "is shard 2/3, which " + shards[2] + " is too");
  refused({shards[0], shards[2]}, shards[0], "shard(s) 1 of that ingest are not among the 2 files given");
  // Another partition of the same corpus.
  const auto halves = ingest_shards(dir_, root_, 2, "half");
  refused({shards[0], shards[1], shards[2], halves[0]}, halves[0], "shard count is 2, theirs 3");
  // Other settings: another hop.
  auto hop32 = options(root_, (dir_ / "hop32.db").string(), WorkShard{2, 3});
  hop32.hop = 32;
  run_pats_ingest(hop32);
  refused({shards[0], shards[1], hop32.db_path}, hop32.db_path, "ingest settings is hop=32, theirs hop=10");
  // The same corpus folder after a change (a file added): another listing.
  testing::write_pats_corpus(root_ + "_other", {{"a", "oliver", "train", 80}, {"b", "jon", "train", 80}});
  fs::rename(root_, root_ + "_kept");
  fs::rename(root_ + "_other", root_);
  run_pats_ingest(options(root_, (dir_ / "changed.db").string(), WorkShard{1, 3}));
  refused({shards[0], (dir_ / "changed.db").string(), shards[2]}, (dir_ / "changed.db").string(),
          "corpus listing (the corpus changed between the shards' runs, or is another corpus)");
  // Another corpus root.
  run_pats_ingest(options(root_ + "_kept", (dir_ / "moved.db").string(), WorkShard{1, 3}));
  refused({shards[0], (dir_ / "moved.db").string(), shards[2]}, (dir_ / "moved.db").string(), "corpus root is");
  // The output among the inputs.
  const auto message = input_error_message([&] { merge_catalog_shards(shards, shards[0]); });
  EXPECT_NE(message.find("is one of the shards given"), std::string::npos) << message;
}

// The merge replaces --out whole: only a catalog (an earlier merge) may be replaced, so a style
// bank, or any other file given by mistake, is kept as it was.
TEST_F(CatalogMerge, RefusesAnOutThatIsNoCatalogAndLeavesItAsItWas) {
  const auto shards = ingest_shards(dir_, root_, 2);
  const auto bank = (dir_ / "bank.db").string();
  {
    SqliteDb db(bank, SqliteDb::Mode::kReadWriteCreate);
    db.exec("CREATE TABLE vectors (speaker TEXT); INSERT INTO vectors VALUES ('ann')");
  }
  const auto text = (dir_ / "notes.db").string();
  std::ofstream(text) << "my notes";
  const auto size = fs::file_size(bank);
  EXPECT_NE(input_error_message([&] { merge_catalog_shards(shards, bank); })
                .find(bank + ": exists and is a style bank, which the merge would replace: choose another --out"),
            std::string::npos);
  EXPECT_EQ(fs::file_size(bank), size);
  EXPECT_EQ(SqliteDb(bank, SqliteDb::Mode::kReadOnly).query_text("SELECT speaker FROM vectors"), "ann");
  EXPECT_NE(input_error_message([&] { merge_catalog_shards(shards, text); }).find(text + ": exists and is no SQLite database"), std::string::npos);
  EXPECT_NE(input_error_message([&] { merge_catalog_shards(shards, dir_.str()); }).find(dir_.str() + ": is a folder"), std::string::npos);
  const auto nowhere = (dir_ / "no" / "such" / "merged.db").string();
  EXPECT_NE(input_error_message([&] { merge_catalog_shards(shards, nowhere); }).find(nowhere + ": cannot be written: its folder"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  const auto empty = (dir_ / "empty.db").string();  // made by mktemp: a new file to write
  std::ofstream(empty).close();
  EXPECT_EQ(merge_catalog_shards(shards, empty).intervals, 8u);
}

// Frames without a pose are recorded with the interval, so the merge cuts around them as ingest does.
TEST(CatalogMergeOfFramesWithoutAPose, CutsAsASingleIngestDoes) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  const auto paths = testing::write_pats_corpus(root, {{"a", "ann"}, {"b", "bob"}, {"c", "cy"}});
  auto iv = read_pats_interval(paths[1]);
  const std::vector<std::size_t> without = {89, 90, 91, 150};  // stored as runs, "89-91,150"
  for (const auto t : without)
    for (std::size_t c = 0; c < kPatsPoseColumns; ++c) iv.pose_data->at(t, c) = 0.0;
  write_pats_interval(paths[1], iv);
  const auto single = (dir / "single.db").string();
  run_pats_ingest(options(root, single));
  EXPECT_EQ(Catalog::open_read_only(single).intervals({{}, {"bob"}}).at(0).frames_without_pose, without);
  const auto out = (dir / "merged.db").string();
  merge_catalog_shards(ingest_shards(dir, root, 2), out);
  EXPECT_EQ(testing::catalog_content(out), testing::catalog_content(single));
  std::size_t bob_segments = 0;
  for (const auto& g : Catalog::open_read_only(out).segments({{}, {"bob"}})) {
    for (const auto t : without) EXPECT_TRUE(g.first_frame + kSegmentFrames <= t || g.first_frame > t) << g.first_frame;
    ++bob_segments;
  }
  EXPECT_EQ(bob_segments, segment_starts(200, kDefaultSegmentHop, without).size());
}

TEST_F(CatalogMerge, ReplacesAnEarlierMergedCatalog) {
  const auto out = (dir_ / "merged.db").string();
  merge_catalog_shards(ingest_shards(dir_, root_, 2), out);
  merge_catalog_shards(ingest_shards(dir_, root_, 3), out);
  EXPECT_EQ(testing::catalog_content(out), testing::catalog_content(single_));
  EXPECT_FALSE(fs::exists(out + ".merging"));
}

}  // namespace
}  // namespace zsm
