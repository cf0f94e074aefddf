// Readers of a catalog (what `catalog stats` reads, through Catalog::open_read_only, and the
// interval loader training uses) running while ingest writes the same catalog: WAL mode lets them
// read without blocking the writer, every read sees whole transactions only, and both sides finish
// with the right results.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"
#include "pipeline/ingest_graph.h"
#include "storage/catalog.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

struct ReaderResult {
  std::size_t rounds = 0;
  std::size_t intervals_loaded = 0;
  std::size_t last_seen = 0;  // intervals of the last round (after ingest had finished)
  std::vector<std::string> problems;  // empty when every read was right
};

// One reader: until `stop` (and once more after it), opens the catalog read-only, reads what
// `catalog stats` reads and checks it against the corpus, and loads one catalogued interval file.
void read_until(const std::string& db, const std::map<std::string, std::size_t>& frames, std::size_t hop,
                const std::atomic<bool>& stop, std::atomic<std::size_t>& readers_started, ReaderResult& out) {
  const ModelConfig config;
  std::size_t seen_before = 0;
  bool last = false;
  while (!last) {
    last = stop.load();
    try {
      const Catalog catalog = Catalog::open_read_only(db);
      const auto intervals = catalog.intervals();
      // Ingest only adds here: what one read saw, the next one sees too.
      if (intervals.size() < seen_before)
        out.problems.push_back("intervals went from " + std::to_string(seen_before) + " to " +
                               std::to_string(intervals.size()));
      seen_before = intervals.size();
      out.last_seen = intervals.size();
      for (const auto& iv : intervals) {
        const auto it = frames.find(iv.interval_id);
        if (it == frames.end() || iv.frames != it->second)
          out.problems.push_back("interval " + iv.interval_id + " has " + std::to_string(iv.frames) + " frames");
      }
      // One SELECT sees one snapshot, and one batch is one transaction: an interval's segments are
      // all there or none.
      std::map<std::string, std::size_t> segments_of;
      for (const auto& seg : catalog.segments()) ++segments_of[seg.interval_id];
      for (const auto& [id, n] : segments_of) {
        const auto it = frames.find(id);
        const std::size_t expected = it == frames.end() ? 0 : segment_starts(it->second, hop).size();
        if (n != expected)
          out.problems.push_back("interval " + id + " has " + std::to_string(n) + " segments, expected " +
                                 std::to_string(expected));
      }
      (void)catalog.speakers();
      (void)catalog.failures();
      if (!intervals.empty()) {
        const auto& iv = intervals[out.rounds % intervals.size()];
        const auto features = load_interval_features(catalog.resolve_path(iv.path), config);
        if (features.frames() != iv.frames)
          out.problems.push_back("loaded " + iv.interval_id + " with " + std::to_string(features.frames()) + " frames");
        ++out.intervals_loaded;
      }
    } catch (const std::exception& e) {
      out.problems.push_back(std::string("read failed: ") + e.what());
    }
    if (out.rounds++ == 0) readers_started.fetch_add(1);
  }
}

TEST(ConcurrentCatalogReaders, ReadWholeBatchesWhileIngestWritesAndAllFinishRight) {
  testing::TempDir dir;
  const std::string root = (dir / "pats").string();
  const std::string db = (dir / "c.db").string();
  std::vector<testing::CorpusInterval> rows;
  std::map<std::string, std::size_t> frames;
  for (int i = 0; i < 24; ++i) {
    std::string id = "iv";
    id += std::to_string(i);
    const std::size_t n = 64 + 16 * static_cast<std::size_t>(i % 5);
    rows.push_back({id, i % 3 == 0 ? "oliver" : (i % 3 == 1 ? "bee" : "seth"), i % 4 ? "train" : "dev", n});
    frames[id] = n;
  }
  testing::write_pats_corpus(root, rows);
  { (void)Catalog::open(db); }  // an empty catalog for the readers to open before ingest's first batch

  IngestOptions options;
  options.root = root;
  options.db_path = db;
  options.jobs = 2;
  options.batch_size = 2;  // 12 transactions for the readers to see one at a time
  options.progress = false;
  options.read_in = IngestOptions::ReadIn::kThreads;

  constexpr std::size_t kReaders = 3;
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> readers_started{0};
  std::vector<ReaderResult> results(kReaders);
  std::vector<std::thread> readers;
  for (std::size_t r = 0; r < kReaders; ++r)
    readers.emplace_back(read_until, db, std::cref(frames), options.hop, std::cref(stop), std::ref(readers_started),
                         std::ref(results[r]));
  while (readers_started.load() < kReaders) std::this_thread::yield();  // every reader is reading

  IngestReport report;
  std::string ingest_error;
  try {
    report = run_pats_ingest(options);
  } catch (const std::exception& e) {
    ingest_error = e.what();
  }
  stop = true;
  for (auto& t : readers) t.join();

  EXPECT_EQ(ingest_error, "");
  EXPECT_EQ(report.intervals_ok, 24u);
  EXPECT_EQ(report.intervals_failed, 0u);
  std::size_t expected_segments = 0;
  for (const auto& [id, n] : frames) expected_segments += segment_starts(n, options.hop).size();
  EXPECT_EQ(report.segments, expected_segments);
  for (std::size_t r = 0; r < kReaders; ++r) {
    EXPECT_EQ(results[r].problems, std::vector<std::string>{}) << "reader " << r;
    // The final round ran after ingest finished: it saw the whole catalog and loaded a file.
    EXPECT_GE(results[r].rounds, 2u) << "reader " << r;
    EXPECT_EQ(results[r].last_seen, 24u) << "reader " << r;
    EXPECT_GE(results[r].intervals_loaded, 1u) << "reader " << r;
  }
  const Catalog after = Catalog::open_read_only(db);
  EXPECT_EQ(after.intervals().size(), 24u);
  EXPECT_EQ(after.segment_count(), expected_segments);
  EXPECT_EQ(after.speakers().size(), 3u);
}

}  // namespace
}  // namespace zsm
