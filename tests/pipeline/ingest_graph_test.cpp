#include "pipeline/ingest_graph.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <algorithm>
#include <set>
#include <sstream>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "storage/sqlite_db.h"
#include "tests/support/catalog_content.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// intervals + segments, in a canonical order, without row ids.
std::string dump(const std::string& db) {
  const Catalog c = Catalog::open_read_only(db);
  std::ostringstream s;
  for (const auto& i : c.intervals())
    s << i.interval_id << ' ' << i.speaker << ' ' << i.split << ' ' << i.frames << ' ' << i.content_hash << ' '
      << i.has_bert << '\n';
  for (const auto& g : c.segments()) s << g.interval_id << ' ' << g.first_frame << ' ' << g.length << '\n';
  return s.str();
}

IngestOptions options_for(const testing::TempDir& dir, std::size_t jobs, const std::string& db = "c.db") {
  IngestOptions o;
  o.root = (dir / "pats").string();
  o.db_path = (dir / db).string();
  o.jobs = jobs;
  o.batch_size = 3;
  o.progress = false;
  return o;
}

TEST(IngestGraph, CataloguesGoodIntervalsAndRecordsEveryBadOne) {
  testing::TempDir dir;
  testing::write_mixed_pats_corpus((dir / "pats").string());
  const auto r = run_pats_ingest(options_for(dir, 2));
  EXPECT_EQ(r.intervals_ok, 8u);
  EXPECT_EQ(r.intervals_unchanged, 0u);
  EXPECT_EQ(r.intervals_skipped, 1u);
  EXPECT_EQ(r.intervals_failed, 4u);  // nan, truncated, gone (row without file), orphan (file without row)
  EXPECT_EQ(r.speakers, 3u);
  std::size_t expected_segments = 0;
  for (int i = 0; i < 8; ++i) expected_segments += segment_starts(i == 3 ? 100 : 70 + 10 * i, kDefaultSegmentHop).size();
  EXPECT_EQ(r.segments, expected_segments);
  std::set<std::string> failed;
  for (const auto& f : r.failures) failed.insert(f.interval_id);
  EXPECT_EQ(failed, (std::set<std::string>{"nan", "truncated", "gone", "orphan"}));
  bool bert_note = false;
  for (const auto& n : r.notes) bert_note |= n.interval_id == "g3" && n.note == "missing key text/bert";
  EXPECT_TRUE(bert_note);

  const Catalog c = Catalog::open_read_only(options_for(dir, 2).db_path);
  EXPECT_EQ(c.failures().size(), 4u);
  EXPECT_EQ(c.meta("corpus_root"), fs::absolute(dir / "pats").lexically_normal().string());
  EXPECT_EQ(c.meta("hop"), "10");
  const auto bee = c.intervals({{}, {"bee"}});
  ASSERT_EQ(bee.size(), 3u);
  EXPECT_FALSE(bee[0].has_bert);  // g3
  EXPECT_TRUE(bee[1].has_bert);
}

// Frames without a pose (all-zero pose/data rows, a person not detected) are in no segment, the
// same read in worker processes as in threads.
TEST(IngestGraph, SegmentsAreCutAroundFramesWithoutAPose) {
  for (const auto read_in : {IngestOptions::ReadIn::kWorkerProcesses, IngestOptions::ReadIn::kThreads}) {
    testing::TempDir dir;
    const auto root = (dir / "pats").string();
    const auto paths = testing::write_pats_corpus(root, {{"gap", "ann", "train", 200}});
    auto iv = read_pats_interval(paths[0]);
    for (std::size_t c = 0; c < kPatsPoseColumns; ++c) iv.pose_data->at(70, c) = 0.0;
    write_pats_interval(paths[0], iv);
    auto options = options_for(dir, 2);
    options.read_in = read_in;
    const auto r = run_pats_ingest(options);
    ASSERT_EQ(r.intervals_ok, 1u);
    std::vector<std::size_t> firsts;
    for (const auto& g : Catalog::open_read_only(options.db_path).segments()) firsts.push_back(g.first_frame);
    std::sort(firsts.begin(), firsts.end());
    EXPECT_EQ(firsts, segment_starts(200, options.hop, {70})) << "in threads: " << (read_in == IngestOptions::ReadIn::kThreads);
    EXPECT_EQ(firsts.front(), 0u);
    for (const auto f : firsts) EXPECT_TRUE(f + kSegmentFrames <= 70 || f > 70) << f;
    ASSERT_EQ(r.notes.size(), 2u);  // and "missing key text/w2v"
    EXPECT_EQ(r.notes[1].note, "pose/data has no pose (all zeros) in 1 of 200 frames (a person not detected): no segment covers them");
  }
}

// A --db made empty beforehand (mktemp), or an SQLite file a first ingest was killed in before it
// made its tables, is a new catalog, not "no catalog": refusing it would block every rerun.
TEST(IngestGraph, AnEmptyCatalogFileIsANewCatalog) {
  testing::TempDir dir;
  testing::write_pats_corpus((dir / "pats").string(), {{"a", "ann", "train", 100}});
  auto options = options_for(dir, 1);
  std::ofstream(options.db_path).close();
  EXPECT_EQ(run_pats_ingest(options).intervals_ok, 1u);
  options.db_path = (dir / "no_tables.db").string();
  SqliteDb(options.db_path, SqliteDb::Mode::kReadWriteCreate).exec("PRAGMA user_version = 0");
  EXPECT_EQ(run_pats_ingest(options).intervals_ok, 1u);
}

TEST(IngestGraph, RerunSkipsUnchangedFilesAndRereadsChangedOnes) {
  testing::TempDir dir;
  testing::write_mixed_pats_corpus((dir / "pats").string());
  const auto first = run_pats_ingest(options_for(dir, 2));
  const auto before = dump(options_for(dir, 2).db_path);
  const auto again = run_pats_ingest(options_for(dir, 2));
  EXPECT_EQ(again.intervals_ok, first.intervals_ok);
  EXPECT_EQ(again.intervals_unchanged, 8u);
  EXPECT_EQ(again.intervals_failed, first.intervals_failed);
  EXPECT_EQ(dump(options_for(dir, 2).db_path), before);

  // Fix the NaN file and break a good one.
  const auto root = (dir / "pats").string();
  write_pats_interval(testing::pats_interval_path(root, "seth", "nan"), testing::make_pats_interval(80, 53));
  auto broken = testing::make_pats_interval(70, 54);
  broken.pose_normalize.reset();
  write_pats_interval(testing::pats_interval_path(root, "oliver", "g0"), broken);
  const auto third = run_pats_ingest(options_for(dir, 1));
  EXPECT_EQ(third.intervals_ok, 8u);
  EXPECT_EQ(third.intervals_unchanged, 7u);
  bool g0_failed = false;
  for (const auto& f : third.failures) g0_failed |= f.interval_id == "g0" && f.reason == "missing key pose/normalize";
  EXPECT_TRUE(g0_failed);
  const Catalog c = Catalog::open_read_only(options_for(dir, 1).db_path);
  EXPECT_EQ(c.intervals({{}, {"oliver"}}).size(), 2u);
  EXPECT_EQ(c.intervals({{}, {"seth"}}).size(), 3u);
}

TEST(IngestGraph, AnotherHopResegmentsAndJobsDoNotChangeTheContent) {
  testing::TempDir dir;
  testing::write_mixed_pats_corpus((dir / "pats").string());
  auto serial = options_for(dir, 1, "serial.db");
  auto parallel = options_for(dir, 2, "parallel.db");
  run_pats_ingest(serial);
  run_pats_ingest(parallel);
  EXPECT_EQ(dump(serial.db_path), dump(parallel.db_path));

  serial.hop = 32;
  const auto r = run_pats_ingest(serial);
  EXPECT_EQ(r.intervals_unchanged, 0u);
  std::size_t expected = 0;
  for (int i = 0; i < 8; ++i) expected += segment_starts(i == 3 ? 100 : 70 + 10 * i, 32).size();
  EXPECT_EQ(r.segments, expected);
  EXPECT_EQ(Catalog::open_read_only(serial.db_path).meta("hop"), "32");
}

TEST(IngestGraph, WorkerProcessesAndInProcessThreadsWriteTheSameCatalog) {
  testing::TempDir dir;
  testing::write_mixed_pats_corpus((dir / "pats").string());
  auto in_workers = options_for(dir, 2, "workers.db");
  auto in_threads = options_for(dir, 2, "threads.db");
  in_threads.read_in = IngestOptions::ReadIn::kThreads;
  const auto w = run_pats_ingest(in_workers);
  const auto t = run_pats_ingest(in_threads);
  EXPECT_TRUE(w.read_in_workers);
  EXPECT_FALSE(t.read_in_workers);
  EXPECT_EQ(w.intervals_ok, 8u);
  // Everything, segment ids included: they are the segments' names hashed, not the order of writing.
  EXPECT_EQ(testing::catalog_content(in_workers.db_path), testing::catalog_content(in_threads.db_path));
  // The same report, in the same order (by file, whatever order the jobs finished in).
  const auto listed = [](const IngestReport& r) {
    std::string out;
    for (const auto& f : r.failures) out += f.stage + ": " + f.path + " " + f.interval_id + ": " + f.reason + "\n";
    for (const auto& n : r.notes) out += n.path + " " + n.interval_id + ": " + n.note + "\n";
    return out;
  };
  EXPECT_FALSE(w.notes.empty());
  EXPECT_EQ(w.failures.size(), 4u);
  EXPECT_EQ(listed(w), listed(t));
  EXPECT_TRUE(std::is_sorted(w.failures.begin(), w.failures.end(),
                             [](const CatalogFailure& a, const CatalogFailure& b) { return a.path < b.path; }));
  // And a rerun in workers finds everything unchanged, as in-process reading does.
  EXPECT_EQ(run_pats_ingest(in_workers).intervals_unchanged, 8u);
}

TEST(IngestGraph, AReaderThatCrashesOrHangsOnAFileFailsThatIntervalOnly) {
  testing::TempDir dir;
  const auto root = (dir / "pats").string();
  std::vector<testing::CorpusInterval> rows;
  for (int i = 0; i < 6; ++i) rows.push_back({"ok" + std::to_string(i), "oliver", "train", 80});
  rows.push_back({"crash-me", "oliver", "train", 80});
  rows.push_back({"hang-me", "oliver", "train", 80});
  testing::write_pats_corpus(root, rows);
  auto o = options_for(dir, 2);
  o.worker_program = ZSM_CRASHING_INGEST_WORKER;  // the real protocol and reader, but it dies on "crash-me"
  o.worker_timeout_seconds = 8;  // long against a read of 80 frames on a loaded machine: only the hang reaches it
  const auto r = run_pats_ingest(o);
  EXPECT_TRUE(r.read_in_workers);
  EXPECT_EQ(r.intervals_ok, 6u);
  ASSERT_EQ(r.intervals_failed, 2u);
  std::map<std::string, std::string> reason;
  for (const auto& f : r.failures) {
    reason[f.interval_id] = f.reason;
    EXPECT_EQ(f.stage, "read_validate") << f.interval_id;  // the node whose work was lost
  }
  // How a lost reply reads is the worker read node's (tests/ingest_worker/interval_worker_read_node_test.cpp).
  EXPECT_NE(reason["crash-me"].find("killed by signal 11"), std::string::npos) << reason["crash-me"];
  EXPECT_NE(reason["hang-me"].find("gave no answer within 8 s"), std::string::npos) << reason["hang-me"];
  EXPECT_EQ(Catalog::open_read_only(o.db_path).intervals().size(), 6u);
}

TEST(IngestGraph, WithoutAWorkerProgramItWarnsAndReadsInProcess) {
  testing::TempDir dir;
  testing::write_mixed_pats_corpus((dir / "pats").string());
  auto o = options_for(dir, 2);
  o.worker_program = (dir / "no-such-worker").string();
  const auto r = run_pats_ingest(o);
  EXPECT_FALSE(r.read_in_workers);
  EXPECT_EQ(r.intervals_ok, 8u);
  EXPECT_EQ(r.intervals_failed, 4u);
}

TEST(IngestGraph, NotAPatsFolder) {
  testing::TempDir dir;
  fs::create_directories(dir / "pats");
  EXPECT_THROW(run_pats_ingest(options_for(dir, 1)), InputError);
}

}  // namespace
}  // namespace zsm
