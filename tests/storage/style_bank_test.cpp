#include "storage/style_bank.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <functional>
#include <cmath>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "storage/catalog.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

const StyleBankModel kModel{"0123456789abcdef0123456789abcdef", "text,speech,pose", 3};

StyleBankSpeakerRecord record(const std::string& name, const std::vector<std::vector<float>>& values,
                              const std::string& condition = "seen") {
  StyleBankSpeakerRecord r;
  r.speaker = name;
  r.condition = condition;
  r.origin = "catalog";
  r.source_segments = values.size();
  for (std::size_t i = 0; i < values.size(); ++i) r.vectors.push_back({"iv_" + name, "train", 10 * i, values[i]});
  return r;
}

void sql(const std::string& path, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(StyleBank, WritesSpeakersAndReadsBackVectorsMeansAndSpreads) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  {
    StyleBank bank = StyleBank::open(path);
    EXPECT_TRUE(bank.checkpoint_hash().empty());
    EXPECT_TRUE(bank.speakers().empty());
    // a: two vectors 2 apart along x: mean in the middle, RMS distance 1.
    bank.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}}), record("b", {{0, 4, 0}}, "unseen")});
  }
  const StyleBank bank = StyleBank::open_read_only(path);
  EXPECT_EQ(bank.checkpoint_hash(), kModel.checkpoint_hash);
  EXPECT_EQ(bank.style_modalities(), kModel.style_modalities);
  EXPECT_EQ(bank.style_dim(), 3u);
  EXPECT_EQ(bank.vector_count(), 3u);
  const auto speakers = bank.speakers();
  ASSERT_EQ(speakers.size(), 2u);
  EXPECT_EQ(speakers[0].speaker, "a");
  EXPECT_EQ(speakers[0].condition, "seen");
  EXPECT_EQ(speakers[0].segments, 2u);
  EXPECT_EQ(speakers[0].mean, (std::vector<float>{2, 0, 0}));
  EXPECT_DOUBLE_EQ(speakers[0].spread, 1.0);
  EXPECT_EQ(speakers[1].condition, "unseen");
  EXPECT_DOUBLE_EQ(speakers[1].spread, 0.0);
  EXPECT_FALSE(bank.speaker("nobody"));
  // The average style: mean of the speaker means, not of all vectors.
  EXPECT_EQ(bank.mean_style(), (std::vector<float>{1, 2, 0}));

  const auto of_a = bank.vectors("a");
  ASSERT_EQ(of_a.size(), 2u);
  EXPECT_EQ(of_a[1].interval_id, "iv_a");
  EXPECT_EQ(of_a[1].first_frame, 10u);
  EXPECT_EQ(of_a[1].values, (std::vector<float>{3, 0, 0}));
  EXPECT_EQ(bank.vectors().size(), 3u);
  const auto by_id = bank.vector(of_a[1].vector_id);
  ASSERT_TRUE(by_id);
  EXPECT_EQ(by_id->speaker, "a");
  const auto by_segment = bank.segment_vector("iv_b", 0);
  ASSERT_TRUE(by_segment);
  EXPECT_EQ(by_segment->values, (std::vector<float>{0, 4, 0}));
  EXPECT_FALSE(bank.segment_vector("iv_b", 10));

  const StyleBankMatrix m = bank.matrix();
  ASSERT_EQ(m.values.rows, 3u);
  ASSERT_EQ(m.values.cols, 3u);
  EXPECT_EQ(m.values.at(2, 1), 4.f);
  EXPECT_EQ(m.speaker_names[m.speaker_of_row[2]], "b");
  EXPECT_EQ(m.speaker_names[m.speaker_of_row[0]], "a");
  EXPECT_EQ(m.vector_ids[1], of_a[1].vector_id);
}

TEST(StyleBank, ReplacingASpeakerReplacesAllItsVectorsAndRemovingTheLastEmptiesTheModel) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank bank = StyleBank::open(path);
  bank.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}})});
  const auto old_ids = bank.vectors("a");
  bank.put_speakers(kModel, {record("a", {{5, 5, 5}})});
  const auto now = bank.vectors("a");
  ASSERT_EQ(now.size(), 1u);
  EXPECT_GT(now[0].vector_id, old_ids[1].vector_id);  // ids are never reused
  EXPECT_EQ(bank.speaker("a")->segments, 1u);
  EXPECT_FALSE(bank.remove_speaker("nobody"));
  EXPECT_TRUE(bank.remove_speaker("a"));
  EXPECT_TRUE(bank.speakers().empty());
  EXPECT_TRUE(bank.vectors().empty());
  EXPECT_TRUE(bank.checkpoint_hash().empty());
  // Empty again: another model may fill it now.
  StyleBankModel other = kModel;
  other.checkpoint_hash = "ffffffffffffffffffffffffffffffff";
  EXPECT_NO_THROW(bank.put_speakers(other, {record("c", {{1, 1, 1}})}));
}

// A style spec names speakers as they are ('#' a vector id, '+' and '*' join and weigh terms):
// a name holding those could be enrolled but never asked for, or "#1" would give vector 1.
TEST(StyleBank, SpeakerNamesAStyleSpecCannotNameAreRefused) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  for (const char* name : {"#1", "o+k", "x*2", " padded", ""}) {
    const auto message = error_of([&] { bank.put_speakers(kModel, {record("a", {{1, 0, 0}}), record(name, {{0, 1, 0}})}); });
    EXPECT_NE(message.find("could not be named in a style spec"), std::string::npos) << name << ": " << message;
  }
  EXPECT_FALSE(bank.speaker("a"));  // nothing of the batch written
  EXPECT_NO_THROW(bank.put_speakers(kModel, {record("lec_cosmic|mirror", {{1, 0, 0}}), record("J\xc3\xbcrgen O.", {{0, 1, 0}})}));
}

TEST(StyleBank, VectorsOfAnotherCheckpointAreRefusedAndNothingIsWritten) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank bank = StyleBank::open(path);
  bank.put_speakers(kModel, {record("a", {{1, 0, 0}})});
  StyleBankModel other = kModel;
  other.checkpoint_hash = "ffffffffffffffffffffffffffffffff";
  const auto message = error_of([&] { bank.put_speakers(other, {record("b", {{1, 1, 1}})}); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(kModel.checkpoint_hash), std::string::npos) << message;
  EXPECT_NE(message.find(other.checkpoint_hash), std::string::npos) << message;
  EXPECT_NE(message.find("style build"), std::string::npos) << message;
  EXPECT_FALSE(bank.speaker("b"));
  EXPECT_NE(error_of([&] { bank.require_model(kModel.checkpoint_hash, "speech,pose"); }).find("speech,pose"), std::string::npos);
  EXPECT_NO_THROW(bank.require_model(kModel.checkpoint_hash, kModel.style_modalities));
  // A bad vector in the middle of a batch: the whole batch is rolled back.
  StyleBankSpeakerRecord bad = record("c", {{1, 2}});
  EXPECT_THROW(bank.put_speakers(kModel, {record("b", {{1, 1, 1}}), bad}), Error);
  EXPECT_FALSE(bank.speaker("b"));
}

TEST(StyleBank, RefusesMissingFilesOtherSchemasAndOtherDatabases) {
  testing::TempDir dir;
  const auto missing = (dir / "none.db").string();
  auto message = error_of([&] { StyleBank::open_read_only(missing); });
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_NE(message.find("style build"), std::string::npos) << message;

  const auto catalog = (dir / "catalog.db").string();
  Catalog::open(catalog);
  message = error_of([&] { StyleBank::open(catalog); });
  EXPECT_NE(message.find("not a zsm-pipeline style bank"), std::string::npos) << message;
  EXPECT_NE(error_of([&] { StyleBank::open_read_only(catalog); }).find("not a zsm-pipeline style bank"), std::string::npos);

  const auto text = (dir / "text.db").string();
  std::ofstream(text) << "this is not SQLite at all, just some text that is long enough to be a header........";
  message = error_of([&] { StyleBank::open_read_only(text); });
  EXPECT_NE(message.find(text), std::string::npos) << message;

  const auto future = (dir / "future.db").string();
  StyleBank::open(future);
  sql(future, "PRAGMA user_version = 7");
  message = error_of([&] { StyleBank::open(future); });
  EXPECT_NE(message.find("schema version 7"), std::string::npos) << message;
  EXPECT_NE(message.find("reads version 1"), std::string::npos) << message;
  EXPECT_NE(error_of([&] { StyleBank::open_read_only(future); }).find("schema version 7"), std::string::npos);

  EXPECT_NE(error_of([&] { StyleBank::open((dir / "no" / "such" / "bank.db").string()); }).find("does not exist"),
            std::string::npos);
  // A folder for the bank: the suggested file is a bank's, not a catalog's.
  const std::string folder_hint = "is a folder, not an SQLite database: give a file name in it (e.g. " + (dir / "bank.db").string() + ")";
  EXPECT_NE(error_of([&] { StyleBank::open(dir.str()); }).find(folder_hint), std::string::npos);
  EXPECT_NE(error_of([&] { StyleBank::open_read_only(dir.str()); }).find(folder_hint), std::string::npos)
      << error_of([&] { StyleBank::open_read_only(dir.str()); });
}

TEST(StyleBank, AmbiguousSegmentNamesAskForTheSpeakerOrTheVectorId) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  auto a = record("a", {{1, 0, 0}});
  auto b = record("b", {{0, 1, 0}});
  b.vectors[0].interval_id = a.vectors[0].interval_id;
  bank.put_speakers(kModel, {a, b});
  const std::string ambiguous = error_of([&] { bank.segment_vector("iv_a", 0); });
  EXPECT_NE(ambiguous.find("is held by speakers a and b; pick one with --of a (or --of b), or name the vector by its id"), std::string::npos)
      << ambiguous;
  EXPECT_EQ(bank.segment_vector("iv_a", 0, "b")->values, (std::vector<float>{0, 1, 0}));
}

TEST(StyleBank, ReadersKeepQueryingWhileAWriterAddsSpeakers) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank::open(path).put_speakers(kModel, {record("s000", {{1, 1, 1}})});
  constexpr int kSpeakers = 60;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    StyleBank w = StyleBank::open(path);
    for (int i = 1; i < kSpeakers; ++i) {
      char name[8];
      std::snprintf(name, sizeof name, "s%03d", i);
      std::vector<std::vector<float>> values(20, std::vector<float>{static_cast<float>(i), 0, 1});
      w.put_speakers(kModel, {record(name, values)});
    }
    done = true;
  });
  const StyleBank reader = StyleBank::open_read_only(path);
  std::size_t reads = 0, last = 0;
  bool consistent = true;
  while (!done || reads == 0) {
    const StyleBankMatrix m = reader.matrix();
    const auto speakers = reader.speakers();
    // Whole speakers only: the matrix holds 1 + 20 k rows, and never fewer than before.
    consistent = consistent && (m.values.rows - 1) % 20 == 0 && m.values.rows >= last;
    last = m.values.rows;
    ++reads;
  }
  writer.join();
  EXPECT_TRUE(consistent);
  EXPECT_GE(reads, 1u);
  EXPECT_EQ(reader.speakers().size(), static_cast<std::size_t>(kSpeakers));
  EXPECT_EQ(reader.matrix().values.rows, 1u + 20u * (kSpeakers - 1));
}

TEST(StyleBankMean, MeanAndSpreadOfKnownVectors) {
  const std::vector<float> a{0, 0}, b{2, 0}, c{1, 3};
  std::vector<float> mean;
  double spread = 0;
  mean_and_spread({&a, &b, &c}, 2, mean, spread);
  EXPECT_FLOAT_EQ(mean[0], 1.f);
  EXPECT_FLOAT_EQ(mean[1], 1.f);
  EXPECT_NEAR(spread, std::sqrt((2.0 + 2.0 + 4.0) / 3.0), 1e-9);
  mean_and_spread({}, 2, mean, spread);
  EXPECT_TRUE(mean.empty());
}

TEST(StyleBank, ContentStampChangesWithEveryWriteByAnyProgram) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank bank = StyleBank::open(path);
  const std::string empty = bank.content_stamp();
  ASSERT_FALSE(empty.empty());
  bank.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}})});
  const std::string one = bank.content_stamp();
  EXPECT_NE(one, empty);
  EXPECT_EQ(bank.content_stamp(), one);  // reads leave it
  EXPECT_EQ(bank.matrix().stamp, one);
  bank.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}})});  // the same speaker rewritten
  const std::string two = bank.content_stamp();
  EXPECT_NE(two, one);
  bank.remove_speaker("a");
  const std::string three = bank.content_stamp();
  EXPECT_NE(three, two);
  bank.put_speakers(kModel, {record("b", {{0, 1, 0}, {0, 2, 0}})});
  const std::string four = bank.content_stamp();
  sql(path, "DELETE FROM vectors WHERE first_frame = 10");  // another program's edit
  EXPECT_NE(bank.content_stamp(), four);
  // Two banks never share a stamp, even written alike.
  StyleBank other = StyleBank::open((dir / "other.db").string());
  EXPECT_NE(other.content_stamp().substr(0, 32), four.substr(0, 32));
  // A bank from before bank ids has no stamp until its next write.
  sql(path, "DELETE FROM meta WHERE key = 'bank_id'");
  EXPECT_EQ(bank.content_stamp(), "");
  bank.put_speakers(kModel, {record("c", {{0, 0, 1}})});
  EXPECT_FALSE(bank.content_stamp().empty());
}

// A bank edited with sqlite3 (or damaged on disk): a vector of another length, or holding NaN or
// infinity, is refused where it is read, naming the bank and the row, never used as a style.
TEST(StyleBank, DamagedVectorsAndMeansAreRefusedNamingTheRow) {
  testing::TempDir dir;
  const auto path = (dir / "bank.db").string();
  StyleBank::open(path).put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}}), record("b", {{0, 4, 0}})});
  std::int64_t first = 0;
  {
    const StyleBank bank = StyleBank::open_read_only(path);
    first = bank.vectors("a").at(0).vector_id;
  }
  sql(path, "UPDATE vectors SET vector = zeroblob(10) WHERE vector_id = " + std::to_string(first));
  {
    const StyleBank bank = StyleBank::open_read_only(path);
    const std::string short_one = "vector " + std::to_string(first) + " (speaker a) has 10 bytes, expected 12: the bank is damaged";
    EXPECT_NE(error_of([&] { bank.vectors("a"); }).find(short_one), std::string::npos) << error_of([&] { bank.vectors("a"); });
    EXPECT_NE(error_of([&] { bank.vector(first); }).find(short_one), std::string::npos);
    EXPECT_NE(error_of([&] { bank.matrix(); }).find("has 10 bytes, expected 12: the bank is damaged"), std::string::npos);
    EXPECT_EQ(bank.vectors("b").size(), 1u);  // the others read
  }
  const float nan_vector[3] = {1, std::nanf(""), 0};
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE vectors SET vector = ? WHERE vector_id = ?", -1, &st, nullptr), SQLITE_OK);
  sqlite3_bind_blob(st, 1, nan_vector, sizeof nan_vector, SQLITE_STATIC);
  sqlite3_bind_int64(st, 2, first);
  ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
  sqlite3_finalize(st);
  ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE speakers SET mean = ? WHERE speaker = 'b'", -1, &st, nullptr), SQLITE_OK);
  const float inf_mean[3] = {0, 4, INFINITY};
  sqlite3_bind_blob(st, 1, inf_mean, sizeof inf_mean, SQLITE_STATIC);
  ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
  sqlite3_finalize(st);
  sqlite3_close(db);
  const StyleBank bank = StyleBank::open_read_only(path);
  EXPECT_NE(error_of([&] { bank.vectors("a"); }).find("vector " + std::to_string(first) + " (speaker a) holds 1 NaN or infinite value (the first at 1)"),
            std::string::npos)
      << error_of([&] { bank.vectors("a"); });
  EXPECT_NE(error_of([&] { bank.matrix(); }).find("(speaker a) holds 1 NaN or infinite value"), std::string::npos);
  EXPECT_NE(error_of([&] { bank.speaker("b"); }).find("the mean style of speaker b holds 1 NaN or infinite value (the first at 2)"),
            std::string::npos)
      << error_of([&] { bank.speaker("b"); });
  EXPECT_NE(error_of([&] { bank.speakers(); }).find(path + ": the mean style of speaker b"), std::string::npos);
  // What the message says to do works: the damaged speaker is found to replace or remove.
  EXPECT_TRUE(bank.speaker_entry("b").has_value());
  StyleBank writable = StyleBank::open(path);
  EXPECT_TRUE(writable.remove_speaker("b"));
  writable.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}})});  // replaced whole
  EXPECT_EQ(writable.vectors("a").size(), 2u);
  EXPECT_EQ(writable.speakers().size(), 1u);
}

// A speaker's rows and mean do not depend on the order its vectors were given in (a build with
// several jobs, the shards of a merge): they are stored in (interval, first frame) order.
TEST(StyleBank, StoresASpeakersVectorsInSegmentOrderWhateverTheOrderGiven) {
  testing::TempDir dir;
  StyleBankSpeakerRecord forward;
  forward.speaker = "a";
  forward.condition = "seen";
  forward.origin = "catalog";
  forward.source_segments = 4;
  forward.vectors = {{"iv_1", "train", 0, {0.1f, 0.2f, 0.3f}},
                     {"iv_1", "train", 40, {0.7f, 1e-8f, 3e7f}},
                     {"iv_2", "dev", 0, {-5.5f, 0.25f, 1.0f / 3}},
                     {"iv_2", "dev", 8, {1e-3f, -2.f, 9.f}}};
  StyleBankSpeakerRecord shuffled = forward;
  std::swap(shuffled.vectors[0], shuffled.vectors[3]);
  std::swap(shuffled.vectors[1], shuffled.vectors[2]);
  StyleBank a = StyleBank::open((dir / "a.db").string());
  StyleBank b = StyleBank::open((dir / "b.db").string());
  a.put_speakers(kModel, {forward});
  b.put_speakers(kModel, {shuffled});
  const auto va = a.vectors("a"), vb = b.vectors("a");
  ASSERT_EQ(va.size(), 4u);
  ASSERT_EQ(vb.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(vb[i].interval_id, forward.vectors[i].interval_id);
    EXPECT_EQ(vb[i].first_frame, forward.vectors[i].first_frame);
    EXPECT_EQ(vb[i].values, va[i].values);
  }
  const auto ma = a.speaker("a")->mean, mb = b.speaker("a")->mean;
  ASSERT_EQ(ma.size(), 3u);
  EXPECT_EQ(0, std::memcmp(ma.data(), mb.data(), 3 * sizeof(float)));
  EXPECT_EQ(a.speaker("a")->spread, b.speaker("a")->spread);
}

StyleBankBuildRecord shard_record(const std::string& shard, const std::string& selection = "sel-1") {
  StyleBankBuildRecord r;
  r.shard = shard;
  r.selection = selection;
  r.settings = "catalog c.db, split all, speakers all";
  r.plan = {{"a", {"seen", 2}}, {"b", {"unseen", 1}}};
  return r;
}

TEST(StyleBank, RecordsAShardedBuildAndRefusesOtherWritersAndOtherBuilds) {
  testing::TempDir dir;
  const auto path = (dir / "shard.db").string();
  StyleBank bank = StyleBank::open(path);
  EXPECT_FALSE(bank.build_record().has_value());
  EXPECT_NO_THROW(bank.require_not_shard("style add"));
  bank.begin_sharded_build(shard_record("1/3"));
  auto r = bank.build_record();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->shard, "1/3");
  EXPECT_EQ(r->selection, "sel-1");
  EXPECT_FALSE(r->complete);
  ASSERT_EQ(r->plan.size(), 2u);
  EXPECT_EQ(r->plan[0].first, "a");
  EXPECT_EQ(r->plan[0].second.condition, "seen");
  EXPECT_EQ(r->plan[0].second.source_segments, 2u);
  EXPECT_EQ(r->plan[1].first, "b");
  EXPECT_EQ(r->plan[1].second.condition, "unseen");
  bank.put_speakers(kModel, {record("a", {{1, 0, 0}, {3, 0, 0}})});
  bank.begin_sharded_build(shard_record("1/3"));  // a rerun of the same shard resumes
  bank.finish_sharded_build(1);
  r = StyleBank::open_read_only(path).build_record();
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->complete);
  EXPECT_EQ(r->segments_failed, 1u);
  EXPECT_EQ(StyleBank::open_read_only(path).speakers().size(), 1u);

  const auto other_shard = error_of([&] { bank.begin_sharded_build(shard_record("2/3")); });
  EXPECT_NE(other_shard.find(path), std::string::npos) << other_shard;
  EXPECT_NE(other_shard.find("is shard 1/3"), std::string::npos) << other_shard;
  const auto other_selection = error_of([&] { bank.begin_sharded_build(shard_record("1/3", "sel-2")); });
  EXPECT_NE(other_selection.find("another selection"), std::string::npos) << other_selection;
  const auto add = error_of([&] { bank.require_not_shard("style add"); });
  EXPECT_NE(add.find(path), std::string::npos) << add;
  EXPECT_NE(add.find("style merge"), std::string::npos) << add;
  EXPECT_TRUE(StyleBank::open_read_only(path).build_record()->complete);  // the refusals changed nothing

  // A bank holding speakers of a whole build is not made a shard.
  const auto whole_path = (dir / "whole.db").string();
  StyleBank whole = StyleBank::open(whole_path);
  whole.put_speakers(kModel, {record("a", {{1, 0, 0}})});
  const auto into_whole = error_of([&] { whole.begin_sharded_build(shard_record("0/3")); });
  EXPECT_NE(into_whole.find(whole_path), std::string::npos) << into_whole;
  EXPECT_NE(into_whole.find("new --bank"), std::string::npos) << into_whole;
  EXPECT_FALSE(whole.build_record().has_value());
}

}  // namespace
}  // namespace zsm
