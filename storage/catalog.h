#pragma once
// The corpus catalog: one SQLite database (WAL) listing speakers, intervals (with which
// modalities each file holds, its size, mtime and content hash), the 64-frame training segments
// cut from each interval, the failures of the last ingest, and a small meta table
// (schema_version, corpus_root, hop). `zsm-pipeline ingest` writes it; training, feature
// extraction and `catalog stats` read it.
//
// Kill safety: each write_batch() and finish_ingest() is one transaction, and an interval's row and
// its segments are always in the same one, so a killed writer leaves whole batches only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace zsm {

inline constexpr std::size_t kSegmentFrames = 64;  // 4.3 s at 15 fps, the model's window
inline constexpr std::size_t kDefaultSegmentHop = 10;
inline constexpr int kCatalogSchemaVersion = 1;

struct CatalogInterval {
  std::string interval_id, speaker, split, path;
  std::size_t frames = 0;
  double start_time = 0, end_time = 0;
  bool has_pose = false, has_log_mel_400 = false, has_log_mel_512 = false, has_bert = false,
       has_tokens = false;
  std::string content_hash;
  // File identity for the change check of a rerun.
  std::uint64_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  // Absent optional keys, "; "-separated: "missing key text/bert; missing key text/w2v".
  std::string notes;
};

struct CatalogSegment {
  std::int64_t segment_id = 0;  // row id: stable while its interval is not re-written
  std::string interval_id;
  std::string speaker;
  std::string split;
  std::string path;
  std::size_t first_frame = 0;
  std::size_t length = kSegmentFrames;
};

struct CatalogFilter {
  std::vector<std::string> splits;
  std::vector<std::string> speakers;
};  // empty = all

// An interval that could not be catalogued, with a reason a person can act on.
struct CatalogFailure {
  std::string interval_id;  // empty when the file name gives none
  std::string speaker;      // empty when unknown
  std::string path;         // the file (h5 or CSV) at fault
  std::string reason;
};

// What a rerun compares to skip an unchanged interval: the file's identity (size, mtime, content
// hash), its CSV row and the hop its segments were cut with.
struct CatalogFileStamp {
  std::string speaker, split, path;
  double start_time = 0, end_time = 0;
  std::uint64_t size_bytes = 0;
  std::int64_t mtime_ns = 0;
  std::string content_hash;
  std::size_t hop = 0;
  std::string notes;  // as CatalogInterval::notes
};

// One transaction's worth of ingest results.
struct CatalogBatch {
  std::vector<CatalogInterval> intervals;          // upserted, with their segments re-cut at `hop`
  std::vector<std::string> remove_interval_ids;    // intervals (and their segments) removed
  std::vector<CatalogFailure> failures;            // replace those of the same (path, interval_id)
  std::vector<std::string> clear_failures_of_ids;  // failures recorded for these interval ids removed
};

// First frames of the segments of an interval of `frames` frames: 0, hop, 2 hop, ... while a full
// kSegmentFrames window fits. Empty when frames < kSegmentFrames. hop must be > 0.
std::vector<std::size_t> segment_starts(std::size_t frames, std::size_t hop);

class Catalog {
 public:
  // Creates the database (and the schema) when missing; migrates an older schema. WAL mode.
  static Catalog open(const std::string& db_path);
  // InputError when the file is missing or not a catalog of this schema.
  static Catalog open_read_only(const std::string& db_path);

  Catalog(Catalog&&) noexcept;
  Catalog& operator=(Catalog&&) noexcept;
  ~Catalog();

  const std::string& path() const { return path_; }

  // The file behind an interval's or segment's `path` column: every reader (train, style build,
  // synthesize, evaluate, render) opens interval files through this one function.
  std::string resolve_path(const std::string& stored_path) const;

  std::vector<CatalogInterval> intervals(const CatalogFilter& filter = {}) const;
  std::vector<CatalogSegment> segments(const CatalogFilter& filter = {}) const;
  std::vector<std::string> speakers() const;
  std::vector<CatalogFailure> failures() const;
  std::optional<std::string> meta(const std::string& key) const;
  void set_meta(const std::string& key, const std::string& value);

  // interval_id -> stamp of every catalogued interval (for the rerun change check).
  std::unordered_map<std::string, CatalogFileStamp> file_stamps() const;
  std::size_t segment_count() const;

  // Applies one batch in one transaction, segments cut with `hop` (> 0).
  void write_batch(const CatalogBatch& batch, std::size_t hop);

  // The last step of an ingest, one transaction: removes the intervals not in `keep_interval_ids`
  // (gone from the corpus), replaces the failures table by `failures`, drops speakers without
  // intervals and sets the given meta keys.
  void finish_ingest(const std::unordered_set<std::string>& keep_interval_ids,
                     const std::vector<CatalogFailure>& failures,
                     const std::vector<std::pair<std::string, std::string>>& meta);

  // Number of write_batch() transactions committed by this object (for tests and logs).
  std::size_t batches_written() const { return batches_written_; }

 private:
  struct Handle;
  Catalog(std::string path, std::unique_ptr<Handle> handle);
  std::string path_;
  std::unique_ptr<Handle> handle_;
  std::size_t batches_written_ = 0;
};

}  // namespace zsm
