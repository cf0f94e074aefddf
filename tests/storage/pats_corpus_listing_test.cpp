#include "storage/pats_corpus_listing.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <map>

#include "core/error.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using testing::CorpusInterval;

bool has_failure(const PatsCorpusListing& l, const std::string& id, const std::string& text) {
  for (const auto& f : l.failures)
    if (f.interval_id == id && f.reason.find(text) != std::string::npos) return true;
  return false;
}

TEST(PatsCorpusListing, JoinsRowsWithFilesAndRecordsBothKindsOfOrphans) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"10", "oliver", "train", 80}, {"11", "oliver", "dev", 80},
                                         {"cmu0000000001", "bee", "test", 80}});
  // A row with no file, a file with no row, and an id PATS lists as missing.
  fs::remove(testing::pats_interval_path(dir.str(), "oliver", "11"));
  write_pats_interval(testing::pats_interval_path(dir.str(), "bee", "orphan"), testing::make_pats_interval(70, 1));
  testing::write_missing_intervals(dir.str(), {"10"});
  // Dot-files are no intervals: macOS' AppleDouble twin of a file, a .Trashes folder.
  std::ofstream(fs::path(testing::pats_interval_path(dir.str(), "bee", "cmu0000000001")).parent_path() / "._cmu0000000001.h5") << "Mac OS X";
  fs::create_directories(dir / "processed" / ".Trashes");
  std::ofstream(dir / "processed" / ".Trashes" / "12.h5") << "x";

  const auto l = list_pats_corpus(dir.str());
  ASSERT_EQ(l.items.size(), 1u);
  EXPECT_EQ(l.items[0].interval_id, "cmu0000000001");
  EXPECT_EQ(l.items[0].speaker, "bee");
  EXPECT_EQ(l.items[0].split, "test");
  EXPECT_NEAR(l.items[0].end_time - l.items[0].start_time, 80 / 15.0, 1e-6);
  EXPECT_EQ(l.skipped_ids, (std::vector<std::string>{"10"}));
  ASSERT_EQ(l.failures.size(), 2u);
  EXPECT_TRUE(has_failure(l, "11", "has no file"));
  EXPECT_TRUE(has_failure(l, "orphan", "has no row in cmu_intervals_df.csv"));
}

TEST(PatsCorpusListing, AnExtensionInCapitalsIsAnIntervalFileAndTheLowerCaseTwinWins) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"10", "oliver", "train", 80}, {"11", "oliver", "dev", 80}});
  const fs::path ten = testing::pats_interval_path(dir.str(), "oliver", "10");
  const fs::path eleven = testing::pats_interval_path(dir.str(), "oliver", "11");
  fs::rename(ten, fs::path(ten).replace_extension(".H5"));  // only 10.H5: read
  fs::copy_file(eleven, fs::path(eleven).replace_extension(".H5"));  // 11.h5 and 11.H5: 11.h5 read

  const auto l = list_pats_corpus(dir.str());
  ASSERT_EQ(l.items.size(), 2u);
  EXPECT_EQ(l.items[0].path, fs::path(ten).replace_extension(".H5").string());
  EXPECT_EQ(l.items[1].path, eleven.string());
  ASSERT_EQ(l.failures.size(), 1u);
  EXPECT_EQ(l.failures[0].path, fs::path(eleven).replace_extension(".H5").string());
  EXPECT_EQ(l.failures[0].reason,
            "not read: 11.h5 is the same interval's file under the same name but for the case of its extension; remove one");
}

TEST(PatsCorpusListing, TransformRowsWithoutFilesAreCountedNotFailed) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"1", "lec_cosmic", "train", 80}});
  std::vector<IntervalRow> rows(3);
  rows[0] = {"1", "lec_cosmic", 0, 80 / 15.0, "", "", "train", 0};       // the original again
  rows[1] = {"1001", "lec_cosmic|mirror", 0, 80 / 15.0, "", "", "train", 0};  // pseudo-speaker, no file
  rows[2] = {"2", "lec_cosmic", 0, 80 / 15.0, "", "", "dev", 0};          // has a file
  write_pats_interval(testing::pats_interval_path(dir.str(), "lec_cosmic", "2"), testing::make_pats_interval(80, 2));
  write_intervals_csv((dir / kTransformsCsvName).string(), rows);
  const auto l = list_pats_corpus(dir.str());
  EXPECT_TRUE(l.failures.empty()) << l.failures[0].reason;
  EXPECT_EQ(l.items.size(), 2u);
  EXPECT_EQ(l.transform_rows_without_file, 1u);
}

TEST(PatsCorpusListing, BadCsvRowsAndDuplicatesAreFailures) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"1", "seth", "train", 80}});
  {
    std::ofstream csv(dir / "cmu_intervals_df.csv", std::ios::app);
    csv << "1,seth,0 days 00:00:00.000000,0 days 00:00:05.333333,x,,1.mp4,train\n";
    csv << "2,seth,yesterday,tomorrow,x,,2.mp4,train\n";
  }
  const auto l = list_pats_corpus(dir.str());
  EXPECT_EQ(l.items.size(), 1u);
  EXPECT_TRUE(has_failure(l, "1", "listed twice"));
  // The row's id and speaker read: its failure names them (found by id, owned by its shard).
  EXPECT_TRUE(has_failure(l, "2", "line 4: start_time or end_time is not a time"));
  for (const auto& f : l.failures)
    if (f.interval_id == "2") {
      EXPECT_EQ(f.speaker, "seth");
    }
}

// A CSV written with ", " between fields: the spaces are no part of the speaker's name.
TEST(PatsCorpusListing, SpacesAroundFieldsAreNoPartOfTheNames) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"1", "seth", "train", 80}});
  std::ofstream(dir / "cmu_intervals_df.csv")
      << "interval_id, speaker, start_time, end_time, delta_time, video_link, video_fn, dataset\n"
      << "1, seth, 0 days 00:00:00.000000, 0 days 00:00:05.333333, x, , 1.mp4, train\n";
  const auto l = list_pats_corpus(dir.str());
  ASSERT_EQ(l.items.size(), 1u) << (l.failures.empty() ? std::string() : l.failures[0].reason);
  EXPECT_EQ(l.items[0].speaker, "seth");
  EXPECT_TRUE(l.failures.empty());
}

// A refused row (a misspelt dataset) is the file's one failure: its file is not also one without a
// row. A row under the wrong speaker names where the file is, once.
TEST(PatsCorpusListing, AFileWhoseRowIsRefusedOrMisplacedIsReportedOnce) {
  testing::TempDir dir;
  testing::write_pats_corpus(dir.str(), {{"1", "seth", "train", 80}, {"2", "seth", "train", 80}, {"3", "seth", "dev", 80}});
  std::ifstream in(dir / "cmu_intervals_df.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.replace(text.find(",train\n"), 7, ",trian\n");  // row of interval 1
  const std::size_t row3 = text.find("\n3,seth,");
  ASSERT_NE(row3, std::string::npos);
  text.replace(row3, 8, "\n3,oliver,");
  std::ofstream(dir / "cmu_intervals_df.csv") << text;

  const auto l = list_pats_corpus(dir.str());
  ASSERT_EQ(l.items.size(), 1u);
  EXPECT_EQ(l.items[0].interval_id, "2");
  ASSERT_EQ(l.failures.size(), 2u) << (l.failures.empty() ? std::string() : l.failures[0].reason);
  EXPECT_TRUE(has_failure(l, "1", "dataset 'trian' is not train, dev or test"));
  EXPECT_TRUE(has_failure(l, "3", "the CSV row (line 4) has no file under speaker oliver, but processed/seth/3.h5 exists: move the file, "
                                  "or fix the row's speaker"))
      << l.failures[1].reason;
}

TEST(PatsCorpusListing, FolderWithoutCsvIsNotPats) {
  testing::TempDir dir;
  try {
    list_pats_corpus(dir.str());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no cmu_intervals_df.csv: not a PATS folder"), std::string::npos);
  }
}

// Every interval, failure and skipped id of a listing in exactly one shard, and the same shard
// after files are added to the corpus; the listing's hash says whether two runs saw the same corpus.
TEST(PatsCorpusListing, ShardsPartitionItemsFailuresAndSkippedIdsStablyAsTheCorpusGrows) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  testing::write_mixed_pats_corpus(root);
  const auto before = list_pats_corpus(root);
  ASSERT_EQ(before.items.size(), 10u);  // g0..g7, nan, truncated: read (and failed) by ingest
  ASSERT_EQ(before.failures.size(), 2u);  // gone, orphan
  ASSERT_EQ(before.skipped_ids.size(), 1u);
  const auto shard_map = [&](const PatsCorpusListing& listing, std::size_t n) {
    std::map<std::string, std::size_t> owner;  // "item id" / "failure id" / "skipped id" -> shard
    for (std::size_t i = 0; i < n; ++i) {
      const auto part = listing_shard(listing, WorkShard{i, n}, root);
      for (const auto& it : part.items) EXPECT_TRUE(owner.emplace("item " + it.interval_id, i).second) << it.interval_id;
      for (const auto& f : part.failures) EXPECT_TRUE(owner.emplace("failure " + f.interval_id, i).second) << f.interval_id;
      for (const auto& id : part.skipped_ids) EXPECT_TRUE(owner.emplace("skipped " + id, i).second) << id;
    }
    EXPECT_EQ(owner.size(), listing.items.size() + listing.failures.size() + listing.skipped_ids.size()) << n;
    return owner;
  };
  for (const std::size_t n : {1u, 2u, 3u}) shard_map(before, n);
  const auto old_owner = shard_map(before, 3);
  EXPECT_EQ(corpus_listing_hash(before, root), corpus_listing_hash(list_pats_corpus(dir.str() + "/pats/."), root));

  // Files added (and a row without file): no earlier interval changes shard; the hash changes.
  std::vector<CorpusInterval> more;
  for (int i = 0; i < 12; ++i) more.push_back({"new" + std::to_string(i), i % 2 ? "oliver" : "maher", "train", 70});
  for (const auto& row : more)
    write_pats_interval(testing::pats_interval_path(root, row.speaker, row.interval_id), testing::make_pats_interval(70, 7));
  std::vector<IntervalRow> csv = read_intervals_csv((fs::path(root) / kIntervalsCsvName).string()).rows;
  for (const auto& row : more) csv.push_back({row.interval_id, row.speaker, 0, 70 / 15.0, "", "", "train", 0});
  write_intervals_csv((fs::path(root) / kIntervalsCsvName).string(), csv);
  const auto after = list_pats_corpus(root);
  ASSERT_EQ(after.items.size(), before.items.size() + more.size());
  const auto new_owner = shard_map(after, 3);
  for (const auto& [name, shard] : old_owner) EXPECT_EQ(new_owner.at(name), shard) << name;

  EXPECT_NE(corpus_listing_hash(before, root), corpus_listing_hash(after, root));
}

}  // namespace
}  // namespace zsm
